/*
 * Test support: where the project's files are. PCL_SQ_SOURCE_DIR is set by test/CMakeLists.txt.
 */
#pragma once

#include <string>

namespace pcl
{
namespace superquadric
{
namespace test
{
/** The project's source root (data/, docs/, ... live below it). */
inline std::string
sourceDir ()
{
  return PCL_SQ_SOURCE_DIR;
}
} // namespace test
} // namespace superquadric
} // namespace pcl
