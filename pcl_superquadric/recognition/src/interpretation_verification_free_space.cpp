/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * InterpretationVerifier's free space: a placed part's visible surface, and where an unseen wildcard could hang.
 */
#include <pcl/superquadric/recognition/interpretation_verification.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace pcl
{
namespace superquadric
{
double
InterpretationVerifier::freeSpaceFraction (int part, int scene_index, const Superquadric &refitted,
                                           FreeSpaceCounts &counts) const
{
  if (const FreeSpaceCounts *cached = free_space_cache_.find (part, scene_index, refitted))
    counts = *cached;
  else
  {
    counts = freeSpaceAt (part, refitted.getRotation (), refitted.getTranslation (),
                          options_.free_space_margin_factor * refitted.getSize ().minCoeff ());
    free_space_cache_.insert (part, scene_index, refitted, counts);
  }
  if (static_cast<int> (counts.observed ()) < options_.min_free_space_samples)
    return -1.0;
  return counts.violatingFraction ();
}

FreeSpaceCounts
InterpretationVerifier::freeSpaceAt (int part, const Eigen::Matrix3d &rotation, const Eigen::Vector3d &translation,
                                     double margin) const
{
  if (local_samples_.size () != model_.parts.size ())
    local_samples_.assign (model_.parts.size (), {});
  std::vector<SurfaceSample> &local = local_samples_[static_cast<std::size_t> (part)];
  if (local.empty () && options_.free_space_samples > 0)
  {
    const ModelPart &mp = model_.parts[static_cast<std::size_t> (part)];
    local = sampleSurfaceUniform (Superquadric (mp.size, mp.e1, mp.e2), options_.free_space_samples,
                                  static_cast<std::uint32_t> (1000 + part));
  }
  std::vector<SurfaceSample> world = local;
  for (SurfaceSample &s : world)
  {
    s.point = rotation * s.point + translation;
    s.normal = rotation * s.normal;
  }
  return free_space_->evaluate (world, margin);
}

bool
InterpretationVerifier::wildcardSeenThrough (int joint, const std::vector<int> &assignment,
                                             const std::vector<Superquadric> &placed, double &least) const
{
  const Joint &to_parent = model_.joints[static_cast<std::size_t> (joint)];
  const int i = joint_parent_[joint];
  const int j = joint_child_[joint];
  if (i < 0 || j < 0 || assignment[static_cast<std::size_t> (i)] < 0 || assignment[static_cast<std::size_t> (j)] >= 0)
    return false;
  const Superquadric &parent = placed[static_cast<std::size_t> (i)];
  // The verdict depends only on the wildcard, the parent's pose and the observation: interpretations that differ
  // elsewhere share it.
  const int parent_scene = assignment[static_cast<std::size_t> (i)];
  if (const UnseenVerdict *cached = unseen_cache_.find (j, parent_scene, parent))
  {
    least = cached->least;
    return cached->seen_through;
  }
  const bool seen_through = wildcardSeenThroughUncached (to_parent, parent, j, least);
  unseen_cache_.insert (j, parent_scene, parent, {seen_through, least});
  return seen_through;
}

bool
InterpretationVerifier::wildcardSeenThroughUncached (const Joint &to_parent, const Superquadric &parent, int j,
                                                     double &least) const
{
  const Eigen::Matrix3d r_i = parent.getRotation ();
  const Eigen::Vector3d p = parent.getTranslation () + r_i * to_parent.parent_offset;
  const ModelPart &mp = model_.parts[static_cast<std::size_t> (j)];
  // The configuration places a part within its tolerance (centre_tolerance_factor times its largest semi-axis): only
  // space seen through farther behind the wildcard than that contradicts it.
  const double margin = options_.centre_tolerance_factor * mp.size.maxCoeff ();
  const Eigen::Vector3d down = -to_parent.child_offset; // in the wildcard's frame: from its joint to its centre
  if (down.norm () < 1e-9)
    return false;
  least = 1.0;
  // True when the wildcard, turned so that its joint-to-centre direction points along \a u (world), is out of
  // sight or mostly explained.
  const auto possible = [&] (const Eigen::Vector3d &u) {
    const Eigen::Matrix3d r_j =
        r_i * Eigen::Quaterniond::FromTwoVectors (down, r_i.transpose () * u).toRotationMatrix ();
    const Eigen::Vector3d centre = p - r_j * to_parent.child_offset;
    if (parent.insideOutside (centre) < 1.0)
      return false; // folded into its parent: not a pose
    const FreeSpaceCounts counts = freeSpaceAt (j, r_j, centre, margin);
    if (static_cast<int> (counts.observed ()) < options_.min_free_space_samples)
    {
      least = 0.0;
      return true;
    }
    least = std::min (least, counts.violatingFraction ());
    return counts.violatingFraction () <= options_.max_unseen_free_space_fraction;
  };
  // Pointing from the parent's centre through the joint first, then 64 directions (a Fibonacci sphere).
  if (possible (r_i * (to_parent.parent_offset.norm () > 1e-9 ? Eigen::Vector3d (to_parent.parent_offset.normalized ())
                                                            : Eigen::Vector3d (down.normalized ()))))
    return false;
  constexpr int kDirections = 64;
  for (int s = 0; s < kDirections; ++s)
  {
    const double z = 1.0 - (2.0 * s + 1.0) / kDirections;
    const double r = std::sqrt (std::max (0.0, 1.0 - z * z));
    const double phi = s * M_PI * (3.0 - std::sqrt (5.0));
    if (possible (Eigen::Vector3d (r * std::cos (phi), r * std::sin (phi), z)))
      return false;
  }
  return true;
}

} // namespace superquadric
} // namespace pcl
