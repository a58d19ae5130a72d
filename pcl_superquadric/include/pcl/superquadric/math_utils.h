/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl
{
namespace superquadric
{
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

} // namespace superquadric
} // namespace pcl
