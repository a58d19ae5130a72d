/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/recognition/part_match_constraints.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

namespace pcl
{
namespace superquadric
{
namespace
{
InertiaOrderedDescriptor
describe (const Eigen::Vector3d &size, double e1, double e2, const Eigen::Vector3d &moments)
{
  std::array<int, 3> order {0, 1, 2};
  // Stable: equal moments keep the local axis order (deterministic).
  std::stable_sort (order.begin (), order.end (), [&moments] (int a, int b) { return moments[a] < moments[b]; });
  InertiaOrderedDescriptor d;
  for (int l = 0; l < 3; ++l)
  {
    d.axis[l] = order[l];
    d.size[l] = size[order[l]];
  }
  // e'_1 = e1 when the lowest moment is about x or y, e2 when it is about z (Sec. 2.5).
  if (order[0] == 2)
    d.shape = Eigen::Vector2d (e2, e1);
  else
    d.shape = Eigen::Vector2d (e1, e2);
  return d;
}

std::string
intervalText (const Interval &interval)
{
  std::ostringstream s;
  s << "[" << interval.min << ", " << interval.max << "]";
  return s.str ();
}

ConstraintCheck
failed (ConstraintFailure failure, bool explain, const std::string &what, double value, const Interval &interval)
{
  ConstraintCheck check;
  check.failure = failure;
  if (explain)
  {
    std::ostringstream s;
    s << what << " = " << value << " not in " << intervalText (interval);
    check.reason = s.str ();
  }
  return check;
}
} // namespace

InertiaOrderedDescriptor
inertiaOrderedDescriptor (const Superquadric &model)
{
  return describe (model.getSize (), model.getEpsilon1 (), model.getEpsilon2 (), model.principalMoments ());
}

InertiaOrderedDescriptor
inertiaOrderedDescriptor (const ModelPart &part)
{
  return inertiaOrderedDescriptor (Superquadric (part.size, part.e1, part.e2));
}

double
extendedVolume (const std::vector<Eigen::Vector3d> &centres, const std::vector<double> &volumes, std::size_t index,
                double distance, const std::vector<bool> &usable, int &neighbours)
{
  neighbours = 0;
  double sum = volumes[index];
  const double d2 = distance * distance;
  for (std::size_t k = 0; k < centres.size (); ++k)
  {
    if (k == index || (!usable.empty () && !usable[k]))
      continue;
    if ((centres[k] - centres[index]).squaredNorm () < d2)
    {
      ++neighbours;
      sum += volumes[k];
    }
  }
  return sum;
}

ConstraintCheck
checkUnaryConstraints (const PartConstraints &constraints, const ScenePartFeatures &features,
                       double extended_volume_sum, int neighbours, bool explain)
{
  if (constraints.extended_volume && neighbours > 0)
  {
    if (!constraints.extended_volume->contains (extended_volume_sum))
      return failed (ConstraintFailure::EXTENDED_VOLUME, explain,
                     "extended volume (" + std::to_string (neighbours + 1) + " parts)", extended_volume_sum,
                     *constraints.extended_volume);
  }
  else if (constraints.volume && !constraints.volume->contains (features.volume))
    return failed (ConstraintFailure::VOLUME, explain, "volume", features.volume, *constraints.volume);
  for (int l = 0; l < 3; ++l)
    if (constraints.size[l] && !constraints.size[l]->contains (features.descriptor.size[l]))
      return failed (ConstraintFailure::SIZE, explain, "size a'_" + std::to_string (l + 1),
                     features.descriptor.size[l], *constraints.size[l]);
  for (int m = 0; m < 2; ++m)
    if (constraints.shape[m] && !constraints.shape[m]->contains (features.descriptor.shape[m]))
      return failed (ConstraintFailure::SHAPE, explain, "shape e'_" + std::to_string (m + 1),
                     features.descriptor.shape[m], *constraints.shape[m]);
  return {};
}

ConstraintCheck
checkDistanceConstraint (const DistanceConstraint &constraint, double distance, bool explain)
{
  if (constraint.distance.contains (distance))
    return {};
  return failed (ConstraintFailure::DISTANCE, explain, "distance to " + constraint.other, distance,
                 constraint.distance);
}

double
partDissimilarity (const InertiaOrderedDescriptor &model, const InertiaOrderedDescriptor &scene)
{
  double d = 0.0;
  for (int l = 0; l < 3; ++l)
    d += std::abs (std::log (std::max (scene.size[l], 1e-12) / std::max (model.size[l], 1e-12)));
  for (int m = 0; m < 2; ++m)
    d += std::abs (scene.shape[m] - model.shape[m]);
  return d;
}

} // namespace superquadric
} // namespace pcl
