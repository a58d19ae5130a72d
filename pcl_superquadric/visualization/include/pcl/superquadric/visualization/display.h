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
  * X display, so every rendering entry point of this library calls this first. The check succeeds when the
  * \c DISPLAY environment variable is set, XOpenDisplay() can connect to it and the server offers the GLX
  * extension. Xvfb (e.g. `xvfb-run -a ...`) satisfies it.
  * \param[out] why empty on success, otherwise a human-readable reason
  * \return true when a display is available
  */
bool
displayAvailable (std::string &why);

} // namespace visualization
} // namespace superquadric
} // namespace pcl
