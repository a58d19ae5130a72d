/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/recognition/support_plane.h>

#include <algorithm>
#include <cmath>

namespace pcl
{
namespace superquadric
{
bool
findSupportPlane (const std::vector<SuperquadricPart> &parts, SupportPlane &plane, double min_fraction)
{
  if (!(min_fraction > 0.0 && min_fraction <= 1.0))
    return false;
  double total = 0.0;
  int best = -1;
  for (std::size_t i = 0; i < parts.size (); ++i)
  {
    total += parts[i].support;
    if (parts[i].type == PartModelType::PLANE && parts[i].model.getPose ().matrix ().allFinite () &&
        (best < 0 || parts[i].support > parts[static_cast<std::size_t> (best)].support))
      best = static_cast<int> (i);
  }
  if (best < 0 || total <= 0.0)
    return false;
  const SuperquadricPart &found = parts[static_cast<std::size_t> (best)];
  if (found.support < min_fraction * total || found.support == 0)
    return false;
  if (!(found.model.getRotation ().col (2).norm () > 0.5))
    return false;
  const Eigen::Vector3d normal = found.model.getRotation ().col (2).normalized ();
  const Eigen::Vector3d point = found.model.getTranslation ();
  // Which side is up: the side of the superquadric parts' centres, weighted by their points.
  double side = 0.0;
  for (const SuperquadricPart &part : parts)
    if (part.type == PartModelType::SUPERQUADRIC && part.model.isValid ())
      side += std::max<double> (part.support, 1.0) * normal.dot (part.model.getTranslation () - point);
  if (!(std::abs (side) > 0.0) || !std::isfinite (side))
    return false;
  plane.normal = (side > 0.0 ? 1.0 : -1.0) * normal;
  plane.point = point;
  plane.label = found.label;
  plane.support = found.support;
  return true;
}

} // namespace superquadric
} // namespace pcl
