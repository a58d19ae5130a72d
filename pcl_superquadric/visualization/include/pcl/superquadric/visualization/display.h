/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <string>

namespace pcl
{
namespace superquadric
{
namespace visualization
{
/** \brief Check, without touching VTK, that an X display usable for OpenGL rendering is available.
  *
  * Debian's VTK 9.1 renders through GLX only (no OSMesa/EGL) and aborts the process when it cannot open the
  * X display or set up GLX, so the library never lets VTK open the display: it connects and checks itself
  * (the same checks as this function) and hands VTK the checked connection. The check succeeds when the
  * \c DISPLAY environment variable is set, XOpenDisplay() can connect to it, the server offers GLX 1.3 or
  * newer with an RGBA window visual with depth and alpha buffers, and an OpenGL context can be created.
  * Xvfb (e.g. `xvfb-run -a ...`) satisfies it.
  *
  * Connection refusals are retried for a few seconds while the display's server exists (for a local display:
  * while its socket exists): an X server started without -noreset, like xvfb-run's, resets whenever its last
  * client disconnects (e.g. the previous check or render) and drops the connections that arrive meanwhile.
  * X protocol and I/O errors during the check are reported, never terminate the process.
  * \param[out] why empty on success, otherwise a human-readable reason
  * \return true when a display is available
  */
bool
displayAvailable (std::string &why);

} // namespace visualization
} // namespace superquadric
} // namespace pcl
