/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Private to pcl_superquadric_visualization (not installed): the X connection the renderer hands to VTK.
 */
#pragma once

#include <memory>
#include <string>

namespace pcl
{
namespace superquadric
{
namespace visualization
{
namespace detail
{
/** \brief A checked connection to the X display of $DISPLAY, for VTK to render on.
  *
  * Why the library opens the connection itself instead of letting VTK do it: Debian's VTK 9.1
  * (vtkXOpenGLRenderWindow) calls abort () when its own XOpenDisplay () fails, when no GLX visual fits, or when
  * no GLX context can be created, and Xlib's default handlers exit () on any X protocol or I/O error. An X
  * server started without -noreset (xvfb-run's default) resets whenever its last client disconnects and drops
  * the connections that arrive during the reset, so "probe the display, close the probe, let VTK connect" fails
  * intermittently, and very often on a loaded machine.
  *
  * open () therefore connects with retries across such transient refusals, checks GLX (version, an RGBA window
  * fbconfig with depth and alpha like the one VTK asks for, and that an OpenGL context can be created), and
  * keeps the connection open for the whole render (so the server cannot reset under VTK). Until the connection
  * is destroyed, X protocol errors on it are recorded instead of exiting and an X I/O error (the server went
  * away) marks it lost instead of exiting; errors on other connections go to the previous handlers.
  */
class XConnection
{
public:
  /** \brief Connect to $DISPLAY and check it for OpenGL rendering.
    * \param[out] why the reason when null is returned
    * \return the connection, or null
    */
  static std::unique_ptr<XConnection>
  open (std::string &why);

  XConnection (const XConnection &) = delete;
  XConnection &
  operator= (const XConnection &) = delete;

  /** \brief Closes the connection (also when it is lost). */
  ~XConnection ();

  /** \brief The Xlib Display *, for vtkRenderWindow::SetDisplayId (). */
  void *
  display () const { return display_; }

  /** \brief Round trip to the server, so that errors of the requests sent so far are reported. */
  void
  sync ();

  /** \brief True when an X I/O error occurred: the server is gone and the connection unusable. */
  bool
  lost () const;

  /** \brief True when an X protocol error occurred (or the connection is lost). */
  bool
  failed () const;

  /** \brief What went wrong, empty when nothing did. */
  std::string
  errors () const;

private:
  explicit XConnection (void *display) : display_ (display) {}

  void *display_;
};

} // namespace detail
} // namespace visualization
} // namespace superquadric
} // namespace pcl
