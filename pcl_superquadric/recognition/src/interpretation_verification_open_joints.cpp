/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * InterpretationVerifier's open joints: the sensor saw through the gap between two joined matched parts.
 */
#include <pcl/superquadric/recognition/interpretation_verification.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace pcl
{
namespace superquadric
{
bool
InterpretationVerifier::jointSeenOpen (int joint, const std::vector<int> &assignment) const
{
  if (options_.openJointSamples (model_.verification) <= 0 || !free_space_ || !free_space_->isReady () ||
      regions_.empty () || joint < 0 || joint >= static_cast<int> (model_.joints.size ()) ||
      assignment.size () != model_.parts.size () || central_ < 0 || assignment[central_] < 0)
    return false;
  return jointOpen (joint, assignment, configure (assignment));
}

bool
InterpretationVerifier::jointOpen (int joint, const std::vector<int> &assignment,
                                   const std::vector<Superquadric> &configured) const
{
  const int parent = joint_parent_[static_cast<std::size_t> (joint)];
  const int child = joint_child_[static_cast<std::size_t> (joint)];
  if (parent < 0 || child < 0)
    return false;
  const int parent_scene = assignment[static_cast<std::size_t> (parent)];
  const int child_scene = assignment[static_cast<std::size_t> (child)];
  if (parent_scene < 0 || child_scene < 0 || parent_scene >= static_cast<int> (regions_.size ()) ||
      child_scene >= static_cast<int> (regions_.size ()))
    return false;
  const Eigen::Vector3d at = jointPoint (joint, configured);
  // Each region's point nearest the joint, over an evenly strided subset of at most 300 points.
  const auto nearest = [&at] (const Eigen::Matrix3Xd &region, Eigen::Vector3d &point) {
    double best = std::numeric_limits<double>::infinity ();
    const Eigen::Index step = std::max<Eigen::Index> (1, region.cols () / 300);
    for (Eigen::Index i = 0; i < region.cols (); i += step)
    {
      const double d = (region.col (i) - at).squaredNorm ();
      if (d < best)
      {
        best = d;
        point = region.col (i);
      }
    }
    return std::isfinite (best);
  };
  Eigen::Vector3d from = Eigen::Vector3d::Zero (), to = Eigen::Vector3d::Zero (); // set by nearest () when it succeeds
  if (!at.allFinite () || !nearest (regions_[static_cast<std::size_t> (parent_scene)], from) ||
      !nearest (regions_[static_cast<std::size_t> (child_scene)], to))
    return false;
  const double scale = std::min (model_.parts[static_cast<std::size_t> (parent)].size.minCoeff (),
                                 model_.parts[static_cast<std::size_t> (child)].size.minCoeff ());
  const double spacing = 0.2 * scale;
  const double gap = (to - from).norm ();
  if (!(spacing > 0.0) || !(gap > scale)) // the regions meet at the joint
    return false;
  const int samples = std::min (1000, static_cast<int> (std::ceil (gap / spacing)));
  std::vector<SurfaceSample> bridge;
  bridge.reserve (static_cast<std::size_t> (samples));
  for (int i = 1; i < samples; ++i)
  {
    SurfaceSample s;
    s.point = from + (to - from) * (static_cast<double> (i) / samples);
    s.normal = (free_space_->getOrigin () - s.point).normalized (); // facing the sensor: every sample is judged
    s.eta = s.omega = 0.0;
    bridge.push_back (s);
  }
  const FreeSpaceCounts counts = free_space_->evaluate (bridge, options_.free_space_margin_factor * scale);
  return static_cast<int> (counts.violating) >= options_.openJointSamples (model_.verification);
}

} // namespace superquadric
} // namespace pcl
