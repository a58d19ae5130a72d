/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/common/euler_zyz.h>
#include <pcl/superquadric/recognition/interpretation_verification.h>
#include <pcl/superquadric/common/math_utils.h>
#include <pcl/superquadric/fitting/superquadric_fitting.h>

#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace pcl
{
namespace superquadric
{
namespace
{
/** Sign-insensitive angle between two axes, in [0, pi/2]. */
double
axisAngle (const Eigen::Vector3d &a, const Eigen::Vector3d &b)
{
  const double c = std::abs (a.normalized ().dot (b.normalized ()));
  return std::acos (std::min (1.0, c));
}

/** At most \a m columns of \a points, evenly strided: deterministic, and spread over all of them. */
Eigen::Matrix3Xd
stridedSubset (const Eigen::Matrix3Xd &points, Eigen::Index m)
{
  if (points.cols () <= m)
    return points;
  Eigen::Matrix3Xd subset (3, m);
  for (Eigen::Index c = 0; c < m; ++c)
    subset.col (c) = points.col (c * points.cols () / m);
  return subset;
}

/** Rotation taking the unit local axis \a k to the unit direction \a s: for the z axis the paper's Eq. 3
  * (phi = atan2 (s_y, s_x), theta = atan2 (sqrt (s_x^2 + s_y^2), s_z), psi = 0); for x and y the minimal
  * rotation (identity when s is the axis itself). */
Eigen::Matrix3d
alignAxis (int k, const Eigen::Vector3d &s)
{
  if (k == 2)
  {
    const double rxy = std::hypot (s.x (), s.y ());
    const double phi = rxy > 1e-12 ? std::atan2 (s.y (), s.x ()) : 0.0;
    return rotationFromEulerZYZ (phi, std::atan2 (rxy, s.z ()), 0.0);
  }
  return Eigen::Quaterniond::FromTwoVectors (Eigen::Vector3d::Unit (k), s).toRotationMatrix ();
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

/** Both poles moved: the larger displacement under the better pairing of the two pole pairs. */
double
poleDisplacement (const Superquadric &before, const Superquadric &after)
{
  const auto p = before.poles ();
  const auto q = after.poles ();
  const double same = std::max ((p[0] - q[0]).norm (), (p[1] - q[1]).norm ());
  const double swapped = std::max ((p[0] - q[1]).norm (), (p[1] - q[0]).norm ());
  return std::min (same, swapped);
}

std::string
fmt (double v)
{
  std::ostringstream s;
  s.precision (3);
  s << v;
  return s.str ();
}
} // namespace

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

Eigen::Matrix3d
InterpretationVerifier::alignedRotation (int part, int scene_index) const
{
  return scene_[scene_index].model.getRotation () *
         Eigen::Quaterniond::FromTwoVectors (Eigen::Vector3d::Unit (main_axis_[part]),
                                             Eigen::Vector3d::Unit (scene_axis_index_[scene_index]))
             .toRotationMatrix ();
}

Eigen::Matrix3Xd
InterpretationVerifier::refitPoints (int scene_index) const
{
  return stridedSubset (regionPoints (scene_index), options_.max_region_points);
}

const Eigen::Matrix3Xd &
InterpretationVerifier::regionPoints (int scene_index) const
{
  if (!regions_.empty ())
    return regions_[scene_index];
  if (!sampled_ready_[scene_index])
  {
    // A regular (eta, omega) grid of the parametric surface: cheap and deterministic (the refit needs points
    // all over the part, not an exactly area-uniform sample).
    const Superquadric &model = scene_[scene_index].model;
    const int rings = std::max (3, static_cast<int> (std::sqrt (options_.surface_samples / 2.0)));
    const int per_ring = std::max (3, options_.surface_samples / rings);
    Eigen::Matrix3Xd points (3, rings * per_ring);
    int c = 0;
    for (int i = 0; i < rings; ++i)
    {
      const double eta = -M_PI / 2.0 + M_PI * (i + 0.5) / rings;
      for (int k = 0; k < per_ring; ++k)
      {
        const double omega = -M_PI + 2.0 * M_PI * (k + 0.5 * (i % 2)) / per_ring;
        points.col (c++) = model.surfacePoint (eta, omega);
      }
    }
    sampled_[scene_index] = points;
    sampled_ready_[scene_index] = true;
  }
  return sampled_[scene_index];
}

std::vector<Superquadric>
InterpretationVerifier::configure (const std::vector<int> &assignment) const
{
  const std::size_t n = model_.parts.size ();
  std::vector<Superquadric> world (n);
  for (std::size_t i = 0; i < n; ++i)
    world[i] = Superquadric (model_.parts[i].size, model_.parts[i].e1, model_.parts[i].e2);
  if (central_ < 0 || assignment.size () != n || assignment[central_] < 0)
    return world;

  // --- The central part: its centre is the matched scene part's; its main axis goes along one of the scene
  // part's axes (the scene part's main axis when nothing else is known) and the roll about it is solved in
  // closed form so that the joints of the matched children come out nearest to where the scene says.
  const Superquadric &central_scene = scene_[assignment[central_]].model;
  const Eigen::Vector3d c0 = central_scene.getTranslation ();
  const int kc = main_axis_[central_];
  std::vector<Eigen::Vector3d> v, w; // R v ~ w for each matched child
  for (const int k : child_joints_[central_])
  {
    const Joint &joint = model_.joints[k];
    const int j = joint_child_[k];
    if (assignment[j] < 0)
      continue;
    const Eigen::Vector3d child_centre = scene_[assignment[j]].model.getTranslation ();
    const Eigen::Vector3d t = child_centre - c0;
    if (joint.type == JointType::RIGID)
    {
      v.push_back (joint.parent_offset - rotationFromEulerZYZ (joint.rotation_zyz) * joint.child_offset);
      w.push_back (t);
    }
    else
    {
      // R_j r_ji ~ (r_ji . e_k) * (+-u_j): the joint lies along the child's main axis, at the end nearer the
      // parent.
      const Eigen::Vector3d uj = scene_axis_[assignment[j]];
      const double along = joint.child_offset[main_axis_[j]];
      const Eigen::Vector3d plus = child_centre + along * uj;
      const Eigen::Vector3d minus = child_centre - along * uj;
      const double sigma = (plus - c0).norm () <= (minus - c0).norm () ? 1.0 : -1.0;
      v.push_back (joint.parent_offset);
      w.push_back (t + sigma * along * uj);
    }
  }
  Eigen::Matrix3d best_rotation = alignedRotation (central_, assignment[central_]);
  if (!v.empty ())
  {
    double best_residual = std::numeric_limits<double>::infinity ();
    for (int m = 0; m < 3; ++m)
      for (const double sign : {1.0, -1.0})
      {
        Eigen::Matrix3d q;
        if (m == kc && sign > 0.0)
          q.setIdentity ();
        else if (m == kc)
          q = Eigen::AngleAxisd (M_PI, Eigen::Vector3d::Unit ((kc + 1) % 3)).toRotationMatrix ();
        else
          q = Eigen::Quaterniond::FromTwoVectors (Eigen::Vector3d::Unit (kc), sign * Eigen::Vector3d::Unit (m))
                  .toRotationMatrix ();
        const Eigen::Matrix3d r0 = central_scene.getRotation () * q;
        const Eigen::Vector3d u = r0.col (kc);
        double a = 0.0, b = 0.0;
        for (std::size_t i = 0; i < v.size (); ++i)
        {
          const Eigen::Vector3d qv = r0 * v[i];
          const Eigen::Vector3d perp = qv - u * u.dot (qv);
          a += w[i].dot (perp);
          b += w[i].dot (u.cross (qv));
        }
        const double alpha = (std::abs (a) + std::abs (b) > 1e-12) ? std::atan2 (b, a) : 0.0;
        const Eigen::Matrix3d r = Eigen::AngleAxisd (alpha, u).toRotationMatrix () * r0;
        double residual = 0.0;
        for (std::size_t i = 0; i < v.size (); ++i)
          residual += (r * v[i] - w[i]).squaredNorm ();
        if (residual < best_residual - 1e-9)
        {
          best_residual = residual;
          best_rotation = r;
        }
      }
  }
  world[central_].setRotation (best_rotation);
  world[central_].setTranslation (c0);

  // --- Joint by joint outwards (breadth first from the central part).
  std::vector<int> queue {central_};
  for (std::size_t head = 0; head < queue.size (); ++head)
  {
    const int i = queue[head];
    const Eigen::Matrix3d r_i = world[i].getRotation ();
    const Eigen::Vector3d c_i = world[i].getTranslation ();
    for (const int k : child_joints_[i])
    {
      const Joint &joint = model_.joints[k];
      const int j = joint_child_[k];
      const Eigen::Vector3d p = c_i + r_i * joint.parent_offset;
      Eigen::Matrix3d r_j = r_i;
      if (joint.type == JointType::RIGID)
        r_j = r_i * rotationFromEulerZYZ (joint.rotation_zyz);
      else
      {
        // Direction of the part's main axis: the matched scene part's main axis (Eq. 3), or, for a wildcard
        // with a matched child, the direction from the joint towards that child; else the neutral pose.
        Eigen::Vector3d axis = Eigen::Vector3d::Zero ();
        Eigen::Vector3d target = Eigen::Vector3d::Zero ();
        const Joint *grandchild_joint = nullptr;
        if (assignment[j] >= 0)
        {
          axis = scene_axis_[assignment[j]];
          target = scene_[assignment[j]].model.getTranslation ();
        }
        else if (const int g = firstMatchedChildJoint (j, assignment); g >= 0)
        {
          const int gi = joint_child_[g];
          target = scene_[assignment[gi]].model.getTranslation ();
          if ((target - p).norm () > 1e-9)
          {
            axis = (target - p).normalized ();
            grandchild_joint = &model_.joints[g];
          }
        }
        if (axis.squaredNorm () > 0.0)
        {
          double best = std::numeric_limits<double>::infinity ();
          for (const double sigma : {1.0, -1.0})
          {
            const Eigen::Matrix3d candidate = r_i * alignAxis (main_axis_[j], r_i.transpose () * (sigma * axis));
            const Eigen::Vector3d c_j = p - candidate * joint.child_offset;
            const Eigen::Vector3d reached =
                grandchild_joint ? Eigen::Vector3d (c_j + candidate * grandchild_joint->parent_offset) : c_j;
            const double miss = (reached - target).norm ();
            if (miss < best - 1e-12)
            {
              best = miss;
              r_j = candidate;
            }
          }
        }
      }
      world[j].setRotation (r_j);
      world[j].setTranslation (p - r_j * joint.child_offset);
      queue.push_back (j);
    }
  }
  return world;
}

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

int
InterpretationVerifier::firstMatchedChildJoint (int part, const std::vector<int> &assignment) const
{
  for (const int k : child_joints_[static_cast<std::size_t> (part)])
    if (assignment[static_cast<std::size_t> (joint_child_[k])] >= 0)
      return k;
  return -1;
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

FitResult
InterpretationVerifier::refit (int part, int scene_index, const Eigen::Matrix3Xd &points, const Superquadric &initial,
                               const SuperquadricFitter &fitter) const
{
  // Interpretations that differ elsewhere often configure a part identically: the refit is a pure function of
  // (part, scene part, initial pose), so it is remembered.
  if (const FitResult *cached = refit_cache_.find (part, scene_index, initial))
    return *cached;
  const FitResult result = fitter.fit (points, initial);
  refit_cache_.insert (part, scene_index, initial, result);
  return result;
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

SuperquadricFitter
InterpretationVerifier::refitter () const
{
  FitOptions fit_options;
  fit_options.mode = FitMode::POSE_ONLY;
  fit_options.cost = FitCost::SOLINA_BAJCSY;
  fit_options.restarts = false;
  fit_options.max_iterations = options_.refit_iterations;
  return SuperquadricFitter (fit_options);
}

Eigen::Vector3d
InterpretationVerifier::jointPoint (int joint, const std::vector<Superquadric> &configured) const
{
  const Superquadric &frame = configured[static_cast<std::size_t> (joint_parent_[static_cast<std::size_t> (joint)])];
  return frame.getRotation () * model_.joints[static_cast<std::size_t> (joint)].parent_offset + frame.getTranslation ();
}

bool
InterpretationVerifier::refitPart (int j, const std::vector<int> &assignment, const SuperquadricFitter &fitter,
                                   VerificationResult &result, double &normalised,
                                   FreeSpaceCounts &judged) const
{
  const auto reject = [&result] (VerificationStage stage, const std::string &reason) {
    result.stage = stage;
    result.reason = reason;
    return false;
  };
  const int scene_index = assignment[static_cast<std::size_t> (j)];
  const std::string what = "part '" + model_.parts[j].name + "' (scene " + std::to_string (scene_[scene_index].label) + ")";
  const Eigen::Index available = regionPoints (scene_index).cols ();
  if (available < options_.min_region_points)
    return reject (VerificationStage::NO_POINTS, what + ": " + std::to_string (available) + " points");
  const Eigen::Matrix3Xd points = refitPoints (scene_index);
  const FitResult fit = refit (j, scene_index, points, result.configured[j], fitter);
  if (!fit.success)
    return reject (VerificationStage::NO_POINTS, what + ": refit failed: " + fit.message);
  result.refitted[j] = fit.model;
  const auto d = model_.verification.max_pole_displacement.find (model_.parts[j].name);
  if (d != model_.verification.max_pole_displacement.end ())
  {
    const double moved = poleDisplacement (result.configured[j], fit.model);
    result.part_error[j] = moved;
    if (moved > d->second)
      return reject (VerificationStage::POLE_DISPLACEMENT,
                     what + ": poles moved " + fmt (moved) + " > D = " + fmt (d->second));
    normalised = d->second > 0.0 ? moved / d->second : 0.0;
  }
  else
  {
    result.part_error[j] = fit.rms_distance;
    if (fit.rms_distance > model_.verification.max_fit_error)
      return reject (VerificationStage::FIT_ERROR, what + ": refit error " + fmt (fit.rms_distance) +
                                                       " > E = " + fmt (model_.verification.max_fit_error));
    normalised = fit.rms_distance / model_.verification.max_fit_error;
  }
  if (free_space_ && free_space_->isReady () && options_.judgesFreeSpace ())
  {
    FreeSpaceCounts counts;
    const double fraction = freeSpaceFraction (j, scene_index, fit.model, counts);
    if (fraction >= 0.0)
    {
      result.part_free_space[j] = fraction;
      judged.violating += counts.violating;
      judged.explained += counts.explained;
      judged.occluded += counts.occluded;
      if (fraction > options_.max_free_space_fraction)
        return reject (VerificationStage::FREE_SPACE,
                       what + ": " + std::to_string (counts.violating) + " of " + std::to_string (counts.observed ()) +
                           " visible surface samples (" + fmt (fraction) + " > " +
                           fmt (options_.max_free_space_fraction) + ") lie where the sensor saw through");
    }
  }
  return true;
}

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
