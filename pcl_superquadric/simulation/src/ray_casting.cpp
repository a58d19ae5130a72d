/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/simulation/ray_casting.h>

#include <limits>

namespace pcl
{
namespace superquadric
{
bool
intersectRayAlignedBox (const Eigen::Vector3d &origin, const Eigen::Vector3d &direction,
                        const Eigen::AlignedBox3d &box, double &t_enter, double &t_exit)
{
  double t0 = -std::numeric_limits<double>::infinity ();
  double t1 = std::numeric_limits<double>::infinity ();
  for (int k = 0; k < 3; ++k)
  {
    const double o = origin[k], d = direction[k];
    const double lo = box.min ()[k], hi = box.max ()[k];
    if (d == 0.0)
    {
      if (o < lo || o > hi)
        return false;
      continue;
    }
    const double inv = 1.0 / d;
    double a = (lo - o) * inv, b = (hi - o) * inv;
    if (a > b)
      std::swap (a, b);
    t0 = std::max (t0, a);
    t1 = std::min (t1, b);
    if (t0 > t1)
      return false;
  }
  if (!(t1 >= 0.0) || !std::isfinite (t0) || !std::isfinite (t1))
    return false;
  t_enter = t0;
  t_exit = t1;
  return true;
}

bool
intersectRaySuperquadric (const Superquadric &sq, const Eigen::Vector3d &origin, const Eigen::Vector3d &direction,
                          double t_min, double t_max, double &t, const RootSearchOptions &options)
{
  if (!(t_max >= t_min))
    return false;
  const Eigen::Vector3d o = sq.toLocal (origin);
  const Eigen::Vector3d d = sq.getRotation ().transpose () * direction;
  const Eigen::Vector3d a = sq.getSize () * (1.0 + 1e-9);
  double t0, t1;
  if (!intersectRayAlignedBox (o, d, Eigen::AlignedBox3d (-a, a), t0, t1))
    return false;
  t0 = std::max (t0, t_min);
  t1 = std::min (t1, t_max);
  if (t0 > t1)
    return false;
  const Eigen::Vector3d size = sq.getSize ();
  const double e1 = sq.getEpsilon1 (), e2 = sq.getEpsilon2 ();
  const auto f = [&] (double s) { return logInsideOutsideLocal (o + s * d, size, e1, e2); };
  return findFirstRoot (f, t0, t1, options, t);
}

bool
intersectRayPlane (const Eigen::Vector3d &point, const Eigen::Vector3d &normal, const Eigen::Vector3d &origin,
                   const Eigen::Vector3d &direction, double t_min, double t_max, double &t)
{
  const double denom = normal.dot (direction);
  if (std::abs (denom) < 1e-12 * normal.norm () * direction.norm ())
    return false;
  const double s = normal.dot (point - origin) / denom;
  if (!(s >= t_min && s <= t_max))
    return false;
  t = s;
  return true;
}

bool
intersectRayBox (const Eigen::Isometry3d &box_pose, const Eigen::Vector3d &half_extents,
                 const Eigen::Vector3d &origin, const Eigen::Vector3d &direction, double t_min, double t_max,
                 double &t, Eigen::Vector3d *normal)
{
  const Eigen::Matrix3d rt = box_pose.linear ().transpose ();
  const Eigen::Vector3d o = rt * (origin - box_pose.translation ());
  const Eigen::Vector3d d = rt * direction;
  double t0, t1;
  if (!intersectRayAlignedBox (o, d, Eigen::AlignedBox3d (-half_extents, half_extents), t0, t1))
    return false;
  if (t1 < t_min || t0 > t_max)
    return false;
  t = std::max (t0, t_min);
  if (normal)
  {
    // The face of the entry point: the coordinate closest to its half extent.
    const Eigen::Vector3d p = o + t * d;
    int k = 0;
    double best = -std::numeric_limits<double>::infinity ();
    for (int i = 0; i < 3; ++i)
    {
      const double r = std::abs (p[i]) / half_extents[i];
      if (r > best)
      {
        best = r;
        k = i;
      }
    }
    Eigen::Vector3d n = Eigen::Vector3d::Zero ();
    n[k] = p[k] >= 0.0 ? 1.0 : -1.0;
    *normal = box_pose.linear () * n;
  }
  return true;
}

} // namespace superquadric
} // namespace pcl
