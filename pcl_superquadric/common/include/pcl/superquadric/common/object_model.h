/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/common/superquadric.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief A closed interval [min, max]. */
struct Interval
{
  /** \brief Lower bound. */
  double min {0.0};
  /** \brief Upper bound (>= min). */
  double max {0.0};
  /** \brief True when min <= value <= max. */
  bool contains (double value) const { return value >= min && value <= max; }
};

/** \brief One part of a part-level object model (Section 2.1 of Krivic & Solina 2004). */
struct ModelPart
{
  /** \brief Part name, unique within the model. */
  std::string name;
  /** \brief Semi-axes a1, a2, a3 (model units, > 0). */
  Eigen::Vector3d size {Eigen::Vector3d::Ones ()};
  /** \brief North-south shape exponent, in (0, 2]. Default 1. */
  double e1 {1.0};
  /** \brief East-west shape exponent, in (0, 2]. Default 1. */
  double e2 {1.0};
};

/** \brief Joint kinds: rigid joints fix the child's rotation, flexible joints leave it free (within limits). */
enum class JointType
{
  RIGID,
  FLEXIBLE
};

/** \brief A joint between a parent and a child part.
  *
  * r_ij (\c parent_offset) is the joint position relative to the parent's centre in the parent's frame, r_ji
  * (\c child_offset) the same point relative to the child's centre in the child's frame. With parent pose
  * (R_i, c_i) and child rotation R_j = R_i * R_joint, the child's centre is c_j = c_i + R_i r_ij - R_j r_ji.
  */
struct Joint
{
  /** \brief Name of the parent part. */
  std::string parent;
  /** \brief Name of the child part. */
  std::string child;
  /** \brief r_ij: the joint position relative to the parent's centre, in the parent's frame (model units). */
  Eigen::Vector3d parent_offset {Eigen::Vector3d::Zero ()};
  /** \brief r_ji: the joint position relative to the child's centre, in the child's frame (model units). */
  Eigen::Vector3d child_offset {Eigen::Vector3d::Zero ()};
  /** \brief Rigid or flexible. Default FLEXIBLE. */
  JointType type {JointType::FLEXIBLE};
  /** \brief Rigid joints: the fixed rotation R_joint as ZYZ angles (phi, theta, psi), radians. Default zero. */
  Eigen::Vector3d rotation_zyz {Eigen::Vector3d::Zero ()};
  /** \brief Flexible joints, optional: limits of the joint's ZYZ angles (phi, theta, psi), radians. Default: unset
    * (no limits). */
  std::optional<std::array<Interval, 3>> limits;
};

/** \brief Binary distance constraint D_ij: distance between the centres of the scene parts matched to this
  * part and to \c other (which must come earlier in the search order). */
struct DistanceConstraint
{
  /** \brief Name of the other part. */
  std::string other;
  /** \brief The allowed centre distance (model units). */
  Interval distance;
};

/** \brief The match-consistency constraint set T_i of one model part (Section 2.5). Absent members are not
  * checked. */
struct PartConstraints
{
  /** \brief Volume V_i (model units cubed). */
  std::optional<Interval> volume;
  /** \brief Extended volume V'_i (model units cubed): summed volume of the scene superquadrics whose centres lie
    * within \c extended_distance (S_i) of the candidate's centre, used when there are such neighbours (otherwise
    * the plain volume interval applies). */
  std::optional<Interval> extended_volume;
  /** \brief S_i, the radius of the extended volume's neighbourhood (model units, > 0 with extended_volume). */
  double extended_distance {0.0};
  /** \brief Size S_{i,l}: the sizes sorted along the minimal-inertia ordering (a'_1, a'_2, a'_3; model units). */
  std::array<std::optional<Interval>, 3> size;
  /** \brief Shape H_{i,m}: e'_1, e'_2 along the minimal-inertia ordering. */
  std::array<std::optional<Interval>, 2> shape;
  /** \brief Distances D_ij to earlier parts. */
  std::vector<DistanceConstraint> distances;
};

/** \brief Verification parameters (Section 2.6, Table 4), the "verification" object of a model file
  * (docs/formats/object_model_format.md). Lengths are in the model's units. */
struct VerificationParameters
{
  /** \brief P: the least number of real (non-wildcard) matches of an accepted interpretation. Default 1;
    * range [1, number of parts]. */
  int min_real_matches {1};
  /** \brief P_c (beyond the paper): the least number of matched parts joined to the central part through matched
    * joints, the central part included. A match whose joint parent is a wildcard is checked by no distance
    * constraint to that parent (where, as in the figurine and human models, D_ij goes to the joint parent: by none)
    * and only loosely by the configuration; P_c keeps such matches from making up P. Default 0 (not checked);
    * range [0, P]. See docs/recognition.md#matches-joined-to-the-central-part-p_c. */
  int min_connected_matches {0};
  /** \brief E: the largest RMS radial distance of the pose-only refit for parts with reliable reconstruction
    * (model units). Default 2.5; > 0. */
  double max_fit_error {2.5};
  /** \brief D_i: the largest pole displacement of the refit, per part name, for parts with unreliable
    * reconstruction (model units, >= 0). Parts without an entry are treated as reliable (checked against E).
    * Default: empty. */
  std::map<std::string, double> max_pole_displacement;
  /** \brief Rigid joints: the largest angle (radians) between the main axes of the matched parts and the model's.
    * Default 0.35; range [0, pi]. */
  double max_rigid_angle {0.35};
  /** \brief Score threshold margin M (beyond the paper): an interpretation whose score (real matches minus their
    * mean normalised refit error) is below P - M fails, for models with more parts than P.
    * VerificationOptions::score_margin overrides it; ModelLearning writes LearningOptions::score_margin. Default 1
    * (no score threshold); range [0, 1]. See docs/recognition.md#score-threshold. */
  double score_margin {1.0};
  /** \brief Open joints (beyond the paper): with P_c, a matched joint is seen open when at least this many samples
    * of the bridge between its two regions, where the configured model puts the joint, lie where the sensor saw
    * through. VerificationOptions::open_joint_samples overrides it; ModelLearning writes
    * LearningOptions::open_joint_samples. Default 0 (not checked); range [0, 1000]. See
    * docs/recognition.md#open-joints. */
  int open_joint_samples {0};
  /** \brief Up axis (beyond the paper): the unit direction, in the central part's frame, that points away from the
    * plane the object rests on (the figurine's head side, +z of its torso). With a support plane in the scene
    * (findSupportPlane(), or InterpretationTreeRecognition::setSupportNormal()), an interpretation fails
    * (VerificationStage::SUPPORT) when this axis, turned by the refitted central part's pose, is more than
    * max_up_angle from the plane's normal: a figurine read upside down or lying. ModelLearning learns both with
    * LearningOptions::learn_up_axis. Default: unset (not checked). See docs/recognition.md#support-plane. */
  std::optional<Eigen::Vector3d> up_axis;
  /** \brief With up_axis: the largest angle (radians) between it, in the scene, and the support plane's normal.
    * Default pi (no limit); range [0, pi]. */
  double max_up_angle {M_PI};
};

/** \brief A part-level object model: superquadric parts, joints, the central part, the search order, the
  * match constraints and the verification parameters. Loaded from a JSON file (docs/formats/object_model_format.md;
  * loadObjectModel()). */
class ObjectModel
{
public:
  /** \brief Object name. */
  std::string name;
  /** \brief Length unit of every size, offset and distance in the file, e.g. "mm" or "m". */
  std::string units {"mm"};
  /** \brief Parts, in file order. */
  std::vector<ModelPart> parts;
  /** \brief Joints; each non-central part is the child of exactly one joint (the parts form a tree). */
  std::vector<Joint> joints;
  /** \brief Name of the central part, which carries the object's pose. */
  std::string central_part;
  /** \brief Part names in the order of the interpretation-tree search. */
  std::vector<std::string> search_order;
  /** \brief Constraint set per part name. */
  std::map<std::string, PartConstraints> constraints;
  /** \brief Verification parameters. */
  VerificationParameters verification;

  /** \brief Index of the part with that name, or -1. */
  int partIndex (const std::string &part_name) const;
  /** \brief The joint whose child is that part, or nullptr (the central part). */
  const Joint *parentJoint (const std::string &part_name) const;
};

/** \brief Joint angles of an articulated pose: the child part's name -> the flexible joint's ZYZ angles. Joints
  * not listed are at zero (the model's neutral pose); rigid joints always use their fixed rotation. */
using JointAngles = std::map<std::string, Eigen::Vector3d>;

/** \brief Parse and validate a JSON object model. On failure returns false and sets \a error to the offending key
  * path and the reason, e.g. "joints[3].child: unknown part 'hand'". */
bool
parseObjectModel (const std::string &json_text, ObjectModel &model, std::string &error);

/** \brief Load and validate a JSON object model file (see parseObjectModel()). */
bool
loadObjectModel (const std::string &path, ObjectModel &model, std::string &error);

/** \brief The model as JSON text (parseObjectModel() reads it back to an equal model). */
std::string
toJson (const ObjectModel &model);

/** \brief Forward kinematics: the world superquadric of every part (index-aligned with model.parts) for an
  * object pose (the central part's pose) and joint angles.
  * \param[in] model a validated model
  * \param[in] object_pose local-to-world pose of the central part
  * \param[in] angles flexible-joint angles by child part name
  */
std::vector<Superquadric>
forwardKinematics (const ObjectModel &model, const Eigen::Isometry3d &object_pose, const JointAngles &angles = {});

} // namespace superquadric
} // namespace pcl
