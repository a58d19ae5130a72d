/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <cmath>

namespace pcl
{
namespace superquadric
{
/** \brief The largest magnitude a coordinate, size or other length read from a file may have (1e15 in the file's
  * units). Squares of such values, and sums of millions of them, stay finite even in single precision
  * (FLT_MAX is about 3.4e38), so no NaN or infinity can come out of the arithmetic; larger values are refused
  * as corrupt input by the readers (superquadric PCD files, scene files, object models) and the tools. */
constexpr double kMaxInputMagnitude = 1e15;

/** \brief True when \a v is finite and |v| <= kMaxInputMagnitude. */
inline bool
isPlausibleInput (double v)
{
  return std::isfinite (v) && std::abs (v) <= kMaxInputMagnitude;
}
} // namespace superquadric
} // namespace pcl
