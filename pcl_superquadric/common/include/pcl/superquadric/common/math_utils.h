/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief Angle between two directions (not necessarily unit), radians in [0, pi]; stable near 0 and pi. */
inline double
directionAngle (const Eigen::Vector3d &a, const Eigen::Vector3d &b)
{
  return std::atan2 (a.cross (b).norm (), a.dot (b));
}

/** \brief \a v as a unit direction; none when it is not finite or (numerically) zero. */
inline std::optional<Eigen::Vector3d>
unitDirection (const Eigen::Vector3d &v)
{
  if (v.allFinite () && v.norm () > 1e-12)
    return v.normalized ();
  return std::nullopt;
}

/** \brief log(exp(a) + exp(b)) without overflow. */
inline double
logSumExp (double a, double b)
{
  const double hi = std::max (a, b);
  const double lo = std::min (a, b);
  return hi + std::log1p (std::exp (lo - hi));
}

/** \brief Smallest magnitude treated as non-zero by safeLogAbs(); keeps logs and 1/x finite. */
constexpr double kTinyMagnitude = 1e-200;

/** \brief log|x| with |x| clamped from below by kTinyMagnitude (finite at x = 0). */
inline double
safeLogAbs (double x)
{
  return std::log (std::max (std::abs (x), kTinyMagnitude));
}

/** \brief Euler beta function B(a, b) = Gamma(a) Gamma(b) / Gamma(a + b), through log-gamma. */
inline double
betaFunction (double a, double b)
{
  return std::exp (std::lgamma (a) + std::lgamma (b) - std::lgamma (a + b));
}

/** \brief The 1st and 99th percentiles of \a values (reordered; not empty): a spread that a few stray points do not
  * widen. */
inline std::pair<double, double>
robustInterval (std::vector<double> &values)
{
  const std::size_t last = values.size () - 1;
  const std::size_t lo = static_cast<std::size_t> (std::floor (0.01 * static_cast<double> (last)));
  const std::size_t hi = static_cast<std::size_t> (std::ceil (0.99 * static_cast<double> (last)));
  std::nth_element (values.begin (), values.begin () + lo, values.end ());
  const double low = values[lo];
  std::nth_element (values.begin (), values.begin () + hi, values.end ());
  return {low, values[hi]};
}

} // namespace superquadric
} // namespace pcl
