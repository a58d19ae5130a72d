/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * InterpretationVerifier (Sec. 2.6): its inputs and caches, and verify (), which runs the checks in order.
 */
#include "interpretation_verification_detail.h"

#include <pcl/superquadric/common/math_utils.h>

#include <cmath>
#include <string>

namespace pcl
{
namespace superquadric
{
using detail::fmt;

const char *
toString (VerificationStage stage)
{
  switch (stage)
  {
  case VerificationStage::ACCEPTED: return "accepted";
  case VerificationStage::SIZE: return "size";
  case VerificationStage::CENTRAL_PART: return "central_part";
  case VerificationStage::CONFIGURATION: return "configuration";
  case VerificationStage::RIGID_JOINT: return "rigid_joint";
  case VerificationStage::JOINT_LIMITS: return "joint_limits";
  case VerificationStage::FIT_ERROR: return "fit_error";
  case VerificationStage::POLE_DISPLACEMENT: return "pole_displacement";
  case VerificationStage::SUPPORT: return "support";
  case VerificationStage::FREE_SPACE: return "free_space";
  case VerificationStage::SCORE: return "score";
  case VerificationStage::NO_POINTS: return "no_points";
  }
  return "unknown";
}

void
InterpretationVerifier::setModel (const ObjectModel &model)
{
  model_ = model;
  local_samples_.clear ();
  free_space_cache_.clear ();
  unseen_cache_.clear ();
  forgetInterpretations ();
  const std::size_t n = model_.parts.size ();
  central_ = model_.partIndex (model_.central_part);
  parent_joint_.assign (n, -1);
  child_joints_.assign (n, {});
  main_axis_.assign (n, 2);
  for (std::size_t i = 0; i < n; ++i)
  {
    const ModelPart &p = model_.parts[i];
    main_axis_[i] = Superquadric (p.size, p.e1, p.e2).minimalInertiaAxisIndex ();
  }
  joint_parent_.assign (model_.joints.size (), -1);
  joint_child_.assign (model_.joints.size (), -1);
  for (std::size_t k = 0; k < model_.joints.size (); ++k)
  {
    const int parent = model_.partIndex (model_.joints[k].parent);
    const int child = model_.partIndex (model_.joints[k].child);
    joint_parent_[k] = parent;
    joint_child_[k] = child;
    if (parent < 0 || child < 0)
      continue;
    parent_joint_[child] = static_cast<int> (k);
    child_joints_[parent].push_back (static_cast<int> (k));
  }
}

void
InterpretationVerifier::setSceneParts (const std::vector<SuperquadricPart> &parts)
{
  scene_ = parts;
  // Main axes once per scene (the principal moments need beta functions).
  scene_axis_.clear ();
  scene_axis_index_.clear ();
  for (const SuperquadricPart &part : parts)
  {
    const int k = part.model.isValid () ? part.model.minimalInertiaAxisIndex () : 2;
    scene_axis_index_.push_back (k);
    scene_axis_.push_back (part.model.getRotation ().col (k));
  }
  forgetInterpretations ();
  sampled_.assign (parts.size (), Eigen::Matrix3Xd ());
  sampled_ready_.assign (parts.size (), false);
}

void
InterpretationVerifier::setFreeSpaceCheck (const std::shared_ptr<const FreeSpaceCheck> &check)
{
  free_space_ = check;
  free_space_cache_.clear ();
  unseen_cache_.clear ();
  rejected_cache_.clear ();
}

void
InterpretationVerifier::setOptions (const VerificationOptions &options)
{
  options_ = options;
  local_samples_.clear ();
  free_space_cache_.clear ();
  unseen_cache_.clear ();
  // Everything remembered depends on the options.
  sampled_.assign (scene_.size (), Eigen::Matrix3Xd ());
  sampled_ready_.assign (scene_.size (), false);
  forgetInterpretations ();
}

void
InterpretationVerifier::setRegions (const std::vector<Eigen::Matrix3Xd> &regions)
{
  regions_ = regions;
  forgetInterpretations ();
}

void
InterpretationVerifier::forgetInterpretations ()
{
  refit_cache_.clear ();
  rejected_cache_.clear ();
  structure_cache_.clear ();
}

void
InterpretationVerifier::setSupportNormal (const Eigen::Vector3d &normal)
{
  support_normal_ = unitDirection (normal);
  forgetInterpretations ();
}

void
InterpretationVerifier::clearSupportNormal ()
{
  support_normal_.reset ();
  forgetInterpretations ();
}

VerificationResult
InterpretationVerifier::verify (const std::vector<int> &assignment) const
{
  const auto cached = rejected_cache_.find (assignment);
  if (cached != rejected_cache_.end ())
  {
    VerificationResult result;
    for (const int s : assignment)
      result.real_matches += s >= 0;
    result.stage = cached->second.stage;
    result.reason = cached->second.reason;
    return result;
  }
  VerificationResult result = verifyUncached (assignment);
  if (!result.accepted () && rejected_cache_.size () < kMaxCachedRejections)
    rejected_cache_.emplace (assignment, Rejection {result.stage, result.reason});
  return result;
}

VerificationResult
InterpretationVerifier::verifyUncached (const std::vector<int> &assignment) const
{
  VerificationResult result;
  const std::size_t n = model_.parts.size ();
  if (assignment.size () != n)
  {
    result.stage = VerificationStage::SIZE;
    result.reason = "assignment does not cover the model's parts";
    return result;
  }
  for (const int s : assignment)
    result.real_matches += s >= 0;
  const auto reject = [&result] (VerificationStage stage, const std::string &reason) -> VerificationResult & {
    result.stage = stage;
    result.reason = reason;
    return result;
  };
  if (result.real_matches < model_.verification.min_real_matches)
    return reject (VerificationStage::SIZE, std::to_string (result.real_matches) + " real matches < P = " +
                                                std::to_string (model_.verification.min_real_matches));
  if (central_ < 0 || assignment[central_] < 0)
    return reject (VerificationStage::CENTRAL_PART, "the central part '" + model_.central_part + "' is a wildcard");
  if (model_.verification.min_connected_matches > 0)
  {
    const int connected = connectedMatches (assignment);
    if (connected < model_.verification.min_connected_matches)
      return reject (VerificationStage::SIZE, std::to_string (connected) +
                                                  " matches joined to the central part through matched joints < P_c = " +
                                                  std::to_string (model_.verification.min_connected_matches));
    int open_joint = -1;
    const int closed = closedConnectedMatches (assignment, open_joint);
    if (closed < model_.verification.min_connected_matches)
    {
      const Joint &j = model_.joints[static_cast<std::size_t> (open_joint)];
      return reject (VerificationStage::SIZE,
                     std::to_string (closed) + " matches joined to the central part through joints not seen open " +
                         "< P_c = " + std::to_string (model_.verification.min_connected_matches) +
                         " (the sensor saw through the gap between '" + j.parent + "' and '" + j.child + "')");
    }
  }

  if (!checkStructureInto (assignment, result))
    return result;

  // Pose-only refit of every matched model part to its region (Eq. 4).
  const SuperquadricFitter fitter = refitter ();
  result.refitted = result.configured;
  result.part_error.assign (n, -1.0);
  result.part_free_space.assign (n, -1.0);
  double normalised_sum = 0.0;
  FreeSpaceCounts judged;
  int judged_parts = 0;
  for (std::size_t j = 0; j < n; ++j)
  {
    if (assignment[j] < 0)
      continue;
    double normalised = 0.0;
    if (!refitPart (static_cast<int> (j), assignment, fitter, result, normalised, judged))
      return result;
    normalised_sum += normalised;
    judged_parts += result.part_free_space[j] >= 0.0;
  }
  // The object's orientation to the plane it rests on (beyond the paper).
  if (model_.verification.up_axis && support_normal_)
  {
    const Eigen::Vector3d up = result.refitted[central_].getRotation () * *model_.verification.up_axis;
    result.up_angle = directionAngle (up, *support_normal_);
    const double limit = options_.maxUpAngle (model_.verification);
    if (result.up_angle > limit)
      return reject (VerificationStage::SUPPORT, "the up axis is tilted " + fmt (result.up_angle * 180.0 / M_PI) +
                                                     " degrees from the support plane's normal (> " +
                                                     fmt (limit * 180.0 / M_PI) + ")");
  }
  if (judged.observed () > 0)
  {
    result.free_space = judged.violatingFraction ();
    // One judged part is the part check's business (max_free_space_fraction).
    if (judged_parts >= 2 && result.free_space > options_.max_object_free_space_fraction)
      return reject (VerificationStage::FREE_SPACE,
                     "the object: " + std::to_string (judged.violating) + " of " + std::to_string (judged.observed ()) +
                         " visible surface samples of its parts (" + fmt (result.free_space) + " > " +
                         fmt (options_.max_object_free_space_fraction) + ") lie where the sensor saw through");
  }
  if (options_.max_unseen_free_space_fraction < 1.0 && free_space_ && free_space_->isReady ())
    for (std::size_t k = 0; k < model_.joints.size (); ++k)
    {
      double least = 0.0;
      if (wildcardSeenThrough (static_cast<int> (k), assignment, result.refitted, least))
        return reject (VerificationStage::FREE_SPACE,
                       "wildcard '" + model_.joints[k].child + "': wherever it could hang from '" +
                           model_.joints[k].parent + "', at least " + fmt (least) +
                           " of its visible surface samples lie where the sensor saw through (> " +
                           fmt (options_.max_unseen_free_space_fraction) + ")");
    }
  result.score = result.real_matches - normalised_sum / result.real_matches;
  const double margin = options_.scoreMargin (model_.verification);
  const double min_score = model_.verification.min_real_matches - margin;
  // Only where one more part could pay for the error: a model of P parts (a one-part model) is left to E and D_i.
  if (margin < 1.0 && static_cast<int> (n) > model_.verification.min_real_matches && result.score < min_score)
    return reject (VerificationStage::SCORE, "score " + fmt (result.score) + " < P - " + fmt (margin) +
                                                 " = " + fmt (min_score));
  result.pose = result.refitted[central_].getPose ();
  return result;
}

} // namespace superquadric
} // namespace pcl
