/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The structural checks of InterpretationVerifier: configuration offsets, rigid joints, joint limits, P_c.
 */
#include "interpretation_verification_detail.h"

#include <pcl/superquadric/common/euler_zyz.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace pcl
{
namespace superquadric
{
using detail::fmt;

namespace
{
/** Sign-insensitive angle between two axes, in [0, pi/2]. */
double
axisAngle (const Eigen::Vector3d &a, const Eigen::Vector3d &b)
{
  const double c = std::abs (a.normalized ().dot (b.normalized ()));
  return std::acos (std::min (1.0, c));
}

double
wrapAngle (double a)
{
  a = std::fmod (a + M_PI, 2.0 * M_PI);
  if (a < 0.0)
    a += 2.0 * M_PI;
  return a - M_PI;
}

bool
withinLimits (const Eigen::Vector3d &zyz, const std::array<Interval, 3> &limits)
{
  // ZYZ angles have two equivalent forms: (phi, theta, psi) and (phi + pi, -theta, psi + pi).
  const Eigen::Vector3d alt (wrapAngle (zyz[0] + M_PI), -zyz[1], wrapAngle (zyz[2] + M_PI));
  for (const Eigen::Vector3d &a : {zyz, alt})
    if (limits[0].contains (a[0]) && limits[1].contains (a[1]) && limits[2].contains (a[2]))
      return true;
  return false;
}
} // namespace

bool
InterpretationVerifier::checkStructureInto (const std::vector<int> &assignment, VerificationResult &result) const
{
  const std::size_t n = model_.parts.size ();
  const auto reject = [&result] (VerificationStage stage, const std::string &reason) {
    result.stage = stage;
    result.reason = reason;
    return false;
  };
  const auto label = [this, &assignment] (int part) {
    return std::to_string (scene_[assignment[part]].label);
  };
  result.configured = configure (assignment);
  // Configuration: each matched part near where the configured model puts it.
  for (std::size_t j = 0; j < n; ++j)
  {
    if (assignment[j] < 0)
      continue;
    const double offset =
        (result.configured[j].getTranslation () - scene_[assignment[j]].model.getTranslation ()).norm ();
    const double tolerance = options_.centre_tolerance_factor * model_.parts[j].size.maxCoeff ();
    if (offset > tolerance)
      return reject (VerificationStage::CONFIGURATION,
                     "part '" + model_.parts[j].name + "' (scene " + label (j) + ") lies " + fmt (offset) +
                         " from its configured position (tolerance " + fmt (tolerance) + ")");
  }
  // Rigid joints: angle between the main axes of the matched parts against the model's.
  for (std::size_t k = 0; k < model_.joints.size (); ++k)
  {
    const Joint &joint = model_.joints[k];
    const int i = joint_parent_[k];
    const int j = joint_child_[k];
    if (i < 0 || j < 0 || assignment[i] < 0 || assignment[j] < 0)
      continue;
    if (joint.type == JointType::RIGID)
    {
      const double model_angle =
          axisAngle (Eigen::Vector3d::Unit (main_axis_[i]),
                     rotationFromEulerZYZ (joint.rotation_zyz) * Eigen::Vector3d::Unit (main_axis_[j]));
      const double scene_angle = axisAngle (scene_axis_[assignment[i]], scene_axis_[assignment[j]]);
      if (std::abs (scene_angle - model_angle) > model_.verification.max_rigid_angle)
        return reject (VerificationStage::RIGID_JOINT,
                       "rigid joint " + joint.parent + "-" + joint.child + ": main axes at " +
                           fmt (scene_angle * 180.0 / M_PI) + " deg, model " + fmt (model_angle * 180.0 / M_PI) +
                           " deg (tolerance " + fmt (model_.verification.max_rigid_angle * 180.0 / M_PI) + ")");
    }
    else if (joint.limits)
    {
      const Eigen::Matrix3d r_joint =
          result.configured[i].getRotation ().transpose () * result.configured[j].getRotation ();
      const Eigen::Vector3d zyz = eulerZYZFromRotation (r_joint);
      if (!withinLimits (zyz, *joint.limits))
        return reject (VerificationStage::JOINT_LIMITS,
                       "joint " + joint.parent + "-" + joint.child + ": angles (" + fmt (zyz[0] * 180 / M_PI) +
                           ", " + fmt (zyz[1] * 180 / M_PI) + ", " + fmt (zyz[2] * 180 / M_PI) +
                           ") deg outside the limits");
    }
  }

  return true;
}

VerificationResult
InterpretationVerifier::checkStructure (const std::vector<int> &assignment) const
{
  VerificationResult result;
  if (assignment.size () != model_.parts.size () || central_ < 0 || assignment[central_] < 0)
    return result;
  const auto cached = structure_cache_.find (assignment);
  if (cached != structure_cache_.end ())
  {
    result.stage = cached->second.stage;
    result.reason = cached->second.reason;
    return result;
  }
  if (!checkStructureInto (assignment, result) && structure_cache_.size () < kMaxCachedRejections)
    structure_cache_.emplace (assignment, Rejection {result.stage, result.reason});
  return result;
}

int
InterpretationVerifier::connectedMatches (const std::vector<int> &assignment) const
{
  int open_joint = -1;
  return countConnected (assignment, false, open_joint);
}

int
InterpretationVerifier::closedConnectedMatches (const std::vector<int> &assignment, int &open_joint) const
{
  return countConnected (assignment, true, open_joint);
}

int
InterpretationVerifier::countConnected (const std::vector<int> &assignment, bool closed_only, int &open_joint) const
{
  open_joint = -1;
  if (central_ < 0 || assignment.size () != model_.parts.size () || assignment[central_] < 0)
    return 0;
  const bool judge = closed_only && options_.openJointSamples (model_.verification) > 0 && free_space_ &&
                     free_space_->isReady () && !regions_.empty ();
  const std::vector<Superquadric> configured = judge ? configure (assignment) : std::vector<Superquadric> ();
  // The joints form a tree rooted at the central part (loadObjectModel checks it): walk the matched subtree.
  std::vector<int> stack {central_};
  int connected = 0;
  while (!stack.empty ())
  {
    const int p = stack.back ();
    stack.pop_back ();
    ++connected;
    for (const int k : child_joints_[static_cast<std::size_t> (p)])
    {
      const int child = joint_child_[k];
      if (assignment[static_cast<std::size_t> (child)] < 0)
        continue;
      if (judge && jointOpen (k, assignment, configured))
      {
        if (open_joint < 0 || k < open_joint)
          open_joint = k;
        continue;
      }
      stack.push_back (child);
    }
  }
  return connected;
}

} // namespace superquadric
} // namespace pcl
