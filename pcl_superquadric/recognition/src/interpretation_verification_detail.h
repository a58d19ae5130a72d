/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Private to pcl_superquadric_recognition (not installed): what the files of InterpretationVerifier share.
 */
#pragma once

#include <pcl/superquadric/recognition/interpretation_verification.h>

#include <sstream>
#include <string>

namespace pcl
{
namespace superquadric
{
namespace detail
{
/** A number in a rejection reason: three significant digits. */
inline std::string
fmt (double v)
{
  std::ostringstream s;
  s.precision (3);
  s << v;
  return s.str ();
}
} // namespace detail
} // namespace superquadric
} // namespace pcl
