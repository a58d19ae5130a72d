/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/common/superquadric.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace pcl
{
namespace superquadric
{
/** \brief Options of the first-root search of an implicit function along a ray segment. */
struct RootSearchOptions
{
  /** \brief Uniform samples of the segment before refinement (brackets the first sign change). Default 64; values
    * below 2 count as 2. */
  int samples {64};
  /** \brief Relative tolerance on the ray parameter t of the root: |dt| <= tolerance * max(1, |t|). Default 1e-9;
    * > 0. */
  double relative_tolerance {1e-9};
  /** \brief Largest number of refinement (Illinois) and golden-section iterations. Default 100; >= 0. */
  int max_iterations {100};
  /** \brief The golden-section search for the minimum of f (grazing rays) stops when its bracket is shorter than
    * this fraction of the segment (or the relative tolerance): f is quadratic near its minimum, so the minimum's
    * value is then known to about (1e-5)^2 of f's curvature scale. Default 1e-5; > 0. */
  double grazing_tolerance {1e-5};
};

/** \brief First root of an implicit function f(t) (f > 0 outside, f <= 0 inside) on [t0, t1].
  *
  * The segment is sampled uniformly; the first sample with f <= 0 brackets the root with the previous sample.
  * When no sample is inside, a golden-section search refines the minimum of f around the smallest sample, which
  * catches grazing rays (for quasi-convex f, e.g. log F of a superquadric with e1, e2 <= 2, this is exact).
  * The bracket is refined with the Illinois variant of regula falsi to the relative tolerance.
  * If f(t0) <= 0 the segment starts inside and t0 is returned.
  * \return true and \a root when the segment hits the surface
  */
template <typename Function>
bool
findFirstRoot (const Function &f, double t0, double t1, const RootSearchOptions &options, double &root)
{
  if (!(t1 >= t0) || !std::isfinite (t0) || !std::isfinite (t1))
    return false;
  double f0 = f (t0);
  if (!(f0 > 0.0))
  {
    if (std::isnan (f0))
      return false;
    root = t0;
    return true;
  }
  const int n = std::max (2, options.samples);
  const double dt = (t1 - t0) / n;
  double lo = t0, flo = f0, hi = 0.0, fhi = 0.0;
  bool bracketed = false;
  int best_i = 0;
  double best_f = f0;
  for (int i = 1; i <= n; ++i)
  {
    const double t = (i == n) ? t1 : t0 + i * dt;
    const double ft = f (t);
    if (ft <= 0.0)
    {
      hi = t;
      fhi = ft;
      bracketed = true;
      break;
    }
    if (ft < best_f)
    {
      best_f = ft;
      best_i = i;
    }
    lo = t;
    flo = ft;
  }
  const auto tol = [&] (double t) { return options.relative_tolerance * std::max (1.0, std::abs (t)); };
  if (!bracketed)
  {
    // Golden-section search for the minimum around the smallest sample: grazing rays.
    double a = t0 + std::max (best_i - 1, 0) * dt;
    double b = std::min (t1, t0 + std::min (best_i + 1, n) * dt);
    const double g = 0.5 * (std::sqrt (5.0) - 1.0);
    double c = b - g * (b - a), d = a + g * (b - a);
    double fc = f (c), fd = f (d);
    const double stop = std::max (tol (b), options.grazing_tolerance * (t1 - t0));
    for (int it = 0; it < options.max_iterations && (b - a) > stop; ++it)
    {
      if (fc <= 0.0 || fd <= 0.0)
        break;
      if (fc < fd)
      {
        b = d;
        d = c;
        fd = fc;
        c = b - g * (b - a);
        fc = f (c);
      }
      else
      {
        a = c;
        c = d;
        fc = fd;
        d = a + g * (b - a);
        fd = f (d);
      }
    }
    if (fc <= 0.0)
    {
      hi = c;
      fhi = fc;
    }
    else if (fd <= 0.0)
    {
      hi = d;
      fhi = fd;
    }
    else
      return false;
    // a is outside (either a sample or a golden point with f > 0 left of the minimum).
    lo = std::max (t0, std::min (a, hi));
    flo = f (lo);
    if (!(flo > 0.0))
    {
      lo = t0;
      flo = f0;
    }
  }
  // Illinois: lo outside (f > 0), hi inside (f <= 0).
  int side = 0;
  for (int it = 0; it < options.max_iterations && (hi - lo) > tol (hi); ++it)
  {
    double c = (lo * fhi - hi * flo) / (fhi - flo);
    if (!(c > lo && c < hi))
      c = 0.5 * (lo + hi);
    const double fc = f (c);
    if (std::isnan (fc))
      break;
    if (fc > 0.0)
    {
      lo = c;
      flo = fc;
      if (side == 1)
        fhi *= 0.5;
      side = 1;
    }
    else
    {
      hi = c;
      fhi = fc;
      if (side == -1)
        flo *= 0.5;
      side = -1;
    }
  }
  root = hi;
  return true;
}

/** \brief Slab test of a ray against an axis-aligned box.
  * \param[in] origin ray origin
  * \param[in] direction ray direction (need not be unit)
  * \param[in] box the box
  * \param[out] t_enter parameter where the ray enters the box (may be negative: origin inside)
  * \param[out] t_exit parameter where the ray leaves the box
  * \return true when the line meets the box with t_exit >= max(t_enter, 0)
  */
bool
intersectRayAlignedBox (const Eigen::Vector3d &origin, const Eigen::Vector3d &direction,
                        const Eigen::AlignedBox3d &box, double &t_enter, double &t_exit);

/** \brief Exact first intersection of a ray with a superquadric surface in [t_min, t_max].
  *
  * The ray is moved to the local frame, clipped to the bounding box [-a, a] and the first root of
  * f(t) = log F(o + t d) is found with findFirstRoot(). Works for exponents down to 0.1 and for grazing rays.
  * A ray starting inside (F(o + t_min d) <= 1) returns t_min.
  * \param[in] sq the superquadric
  * \param[in] origin ray origin, world
  * \param[in] direction ray direction, world, unit length (t is then a Euclidean distance)
  * \param[in] t_min smallest accepted t (use 0 for "nothing behind the origin")
  * \param[in] t_max largest accepted t
  * \param[out] t the ray parameter of the hit
  * \param[in] options root search options
  * \return true on a hit
  */
bool
intersectRaySuperquadric (const Superquadric &sq, const Eigen::Vector3d &origin, const Eigen::Vector3d &direction,
                          double t_min, double t_max, double &t, const RootSearchOptions &options = {});

/** \brief Intersection of a ray with an infinite plane (two-sided) in [t_min, t_max].
  * \param[in] point a point of the plane \param[in] normal the plane normal (any length, non-zero) */
bool
intersectRayPlane (const Eigen::Vector3d &point, const Eigen::Vector3d &normal, const Eigen::Vector3d &origin,
                   const Eigen::Vector3d &direction, double t_min, double t_max, double &t);

/** \brief Intersection of a ray with a solid box given by its local-to-world pose and half extents.
  * A ray starting inside returns t_min. \param[out] normal the outward world normal at the hit, optional */
bool
intersectRayBox (const Eigen::Isometry3d &box_pose, const Eigen::Vector3d &half_extents,
                 const Eigen::Vector3d &origin, const Eigen::Vector3d &direction, double t_min, double t_max,
                 double &t, Eigen::Vector3d *normal = nullptr);

} // namespace superquadric
} // namespace pcl
