/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/visualization/display.h>

#include <cstdlib>

// Xlib defines macros (Bool, Status, None, Success, ...) that clash with PCL, Eigen and VTK: keep it last and
// in this translation unit only.
#include <X11/Xlib.h>

namespace pcl
{
namespace superquadric
{
namespace visualization
{
bool
displayAvailable (std::string &why)
{
  why.clear ();
  const char *name = std::getenv ("DISPLAY");
  if (name == nullptr || *name == '\0')
  {
    why = "the DISPLAY environment variable is not set";
    return false;
  }
  Display *display = XOpenDisplay (nullptr);
  if (display == nullptr)
  {
    why = std::string ("cannot open the X display '") + name + "'";
    return false;
  }
  int opcode = 0;
  int first_event = 0;
  int first_error = 0;
  const bool has_glx = XQueryExtension (display, "GLX", &opcode, &first_event, &first_error) != 0;
  XCloseDisplay (display);
  if (!has_glx)
  {
    why = std::string ("the X display '") + name + "' has no GLX (OpenGL) extension";
    return false;
  }
  return true;
}

} // namespace visualization
} // namespace superquadric
} // namespace pcl
