/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/recognition/free_space_check.h>
#include <pcl/superquadric/common/object_model.h>
#include <pcl/superquadric/common/superquadric.h>
#include <pcl/superquadric/fitting/superquadric_fitting.h>
#include <pcl/superquadric/common/superquadric_part.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief Which verification step rejected an interpretation (Sec. 2.6), in the order they are applied. */
enum class VerificationStage
{
  ACCEPTED,
  SIZE,           ///< fewer than P real matches (or than P_c matches joined to the central part)
  CENTRAL_PART,   ///< the central part is a wildcard (the object pose cannot be configured)
  CONFIGURATION,  ///< a matched scene part is too far from where the configured model puts its part
  RIGID_JOINT,    ///< the angle between the main axes of rigidly joined parts differs from the model's
  JOINT_LIMITS,   ///< a flexible joint's configured angles are outside the model's limits
  FIT_ERROR,      ///< pose-only refit error above E (reliable parts)
  POLE_DISPLACEMENT, ///< pose-only refit moved a pole more than D_i (unreliable parts)
  SUPPORT,        ///< the object's up axis is tilted from the support plane's normal by more than the model allows
  FREE_SPACE,     ///< a refitted part's visible surface lies where the sensor saw through it (setFreeSpaceCheck())
  SCORE,          ///< the score is below P - VerificationOptions::score_margin
  NO_POINTS       ///< a matched part has too few points to refit
};

/** \brief Short name of a stage ("accepted", "size", "configuration", ...). */
const char *
toString (VerificationStage stage);

/** \brief Tunables of the verification that the paper leaves open. Every member documents its default and range;
  * the checks beyond the paper are described in docs/recognition.md#verification. */
struct VerificationOptions
{
  /** \brief Configuration check: a matched scene part's centre may lie at most this factor times the model part's
    * largest semi-axis from the centre the configured model (Eq. 3) gives that part. Default 1.0; > 0
    * (pcl_sq_recognize -tolerance). */
  double centre_tolerance_factor {1.0};
  /** \brief Unseen wildcards (beyond the paper; only with a FreeSpaceCheck): the largest fraction of a wildcard's
    * observed surface samples that may lie where the sensor saw through, in the least violating of the poses it
    * could hang in. A wildcard hanging from a matched part is hidden or missing, so some pose of it must be out of
    * sight; when every pose exceeds the fraction the interpretation fails (VerificationStage::FREE_SPACE). The poses
    * put the wildcard's joint on its refitted parent and point the part from the parent's centre through the joint,
    * then turn it about the joint in 64 directions (poses with its centre inside the parent are skipped). The margin
    * is centre_tolerance_factor times the wildcard's largest semi-axis; a pose with fewer than
    * min_free_space_samples observed samples is out of sight. Default 0.3 (chosen on the benchmark sets:
    * docs/recognition.md#unseen-wildcards); range [0, 1], 1 or more turns the check off
    * (pcl_sq_recognize -unseen_free_space). */
  double max_unseen_free_space_fraction {0.3};
  /** \brief Refit: the largest number of a region's points used (an evenly strided, deterministic subset). Default
    * 200; >= 1. */
  int max_region_points {200};
  /** \brief Without a range image: the approximate number of points taken on a regular (eta, omega) grid of the
    * scene superquadric's surface as its region. Default 300; >= 1. */
  int surface_samples {300};
  /** \brief Refit: a matched part with fewer region points than this fails (VerificationStage::NO_POINTS). Default
    * 12; >= 1. */
  int min_region_points {12};
  /** \brief Levenberg-Marquardt iterations of each pose-only refit. Default 20; >= 1. */
  int refit_iterations {20};
  /** \brief Free space (only with a FreeSpaceCheck: InterpretationTreeRecognition makes one from an organized input
    * cloud and its sensor origin): the largest fraction of a refitted matched part's observed surface samples that
    * may lie nearer than what the sensor saw along their rays by more than the margin (the sensor looked through the
    * part). A part above it fails and becomes a wildcard in the next interpretation, so a strict value costs a
    * match, not the object, except for one-part models. Default 0.3 (chosen on the benchmark sets:
    * docs/recognition.md#free-space); range [0, 1], 1 or more turns the check off (pcl_sq_recognize -free_space). */
  double max_free_space_fraction {0.3};
  /** \brief Free space of the whole object (beyond the paper): the largest fraction of the observed surface samples
    * of all judged parts together (VerificationResult::free_space) that may lie in seen free space. Each part may be
    * partial and is allowed max_free_space_fraction on its own; an object whose parts each stand a little beside
    * their data (clutter arranged like the model) is not a view of it. Judged only with two or more judged parts.
    * Default 0.1 (chosen on the benchmark sets: docs/recognition.md#free-space-of-the-whole-object); range [0, 1],
    * 1 or more turns the check off (pcl_sq_recognize -object_free_space). */
  double max_object_free_space_fraction {0.1};
  /** \brief Score threshold margin M, relative to the size threshold P (VerificationParameters::min_real_matches;
    * beyond the paper): an interpretation fails (VerificationStage::SCORE) when its score (VerificationResult::score:
    * real matches minus their mean normalised refit error, each error in [0, 1]) is below P - M. At M = 0.5 an
    * interpretation of only P parts must fit on average within half of its limits (E, D_i), while one more part pays
    * for any error. Applied only to models with more parts than P (a one-part model is left to E and D_i). Range
    * [0, 1]; 1 turns it off (every interpretation of P or more parts scores above P - 1). Unset (the default), the
    * model's VerificationParameters::score_margin applies; set, it overrides it (pcl_sq_recognize -score_margin).
    * See docs/recognition.md#score-threshold. */
  std::optional<double> score_margin;
  /** \brief The score margin M used for \a model: score_margin when set, else the model's. */
  double scoreMargin (const VerificationParameters &model) const { return score_margin.value_or (model.score_margin); }
  /** \brief True when either free-space check (a part's, the whole object's) is on: only then are the refitted
    * parts judged against free space. */
  bool judgesFreeSpace () const { return max_free_space_fraction < 1.0 || max_object_free_space_fraction < 1.0; }
  /** \brief Free space: the margin, as a factor of the part's smallest semi-axis (so it scales with the model:
    * millimetres for the figurine, centimetres for a person in metres); the margin is at least the spread of the
    * ranges the sensor saw around the ray (FreeSpaceCheck::evaluate: noise, depth steps, silhouettes). Default 0.5;
    * >= 0. */
  double free_space_margin_factor {0.5};
  /** \brief Free space: surface samples per model part (uniform by area over its closed surface, fixed seed; about
    * half face the sensor). Default 400; >= 1. */
  int free_space_samples {400};
  /** \brief Free space: a part (or an unseen wildcard's pose) with fewer observed samples facing the sensor than
    * this is not judged (mostly hidden, or outside the image). Default 20; >= 1. */
  int min_free_space_samples {20};
  /** \brief Open joints (beyond the paper; only with regions, a FreeSpaceCheck, and a model with P_c,
    * VerificationParameters::min_connected_matches): the number of bridge samples in seen free space that open a
    * joint. The parts of one object meet at their joints, or the gap between them is hidden; clutter set out like
    * the model leaves gaps the sensor looked through. At each matched joint, where the configured model (Eq. 3) puts
    * it, the bridge from the parent's region point nearest the joint to the child's is judged when it is longer than
    * the smaller of the two model parts' smallest semi-axes; its samples are a fifth of that semi-axis apart and
    * judged with FreeSpaceCheck::evaluate (margin free_space_margin_factor times that semi-axis). A child across an
    * open joint, and everything below it, does not count towards P_c. 0 turns it off; range [0, 1000] in
    * pcl_sq_recognize -open_joint. Unset (the default), the model's VerificationParameters::open_joint_samples
    * applies; set, it overrides it. See docs/recognition.md#open-joints. */
  std::optional<int> open_joint_samples;
  /** \brief Support plane (beyond the paper): the largest angle (radians) between the model's up axis
    * (VerificationParameters::up_axis) in the scene and the support plane's normal. Range [0, pi]; pi turns the
    * check off. Unset (the default), the model's VerificationParameters::max_up_angle applies; set, it overrides it
    * (pcl_sq_recognize -up_angle, in degrees). See docs/recognition.md#support-plane. */
  std::optional<double> max_up_angle;
  /** \brief The up-axis angle limit used for \a model: max_up_angle when set, else the model's. */
  double maxUpAngle (const VerificationParameters &model) const { return max_up_angle.value_or (model.max_up_angle); }
  /** \brief The open-joint sample count used for \a model: open_joint_samples when set, else the model's. */
  int openJointSamples (const VerificationParameters &model) const
  {
    return open_joint_samples.value_or (model.open_joint_samples);
  }
};

/** \brief Outcome of verifying one interpretation. */
struct VerificationResult
{
  VerificationStage stage {VerificationStage::ACCEPTED};
  /** \brief Why it was rejected (empty when accepted). */
  std::string reason;
  /** \brief Real (non-wildcard) matches. */
  int real_matches {0};
  /** \brief Score: real matches minus the mean normalised refit error of the matched model parts (error / E or pole
    * displacement / D_i, each in [0, 1]); in (real - 1, real]. */
  double score {0.0};
  /** \brief The configured model (Eq. 3), index-aligned with model.parts. */
  std::vector<Superquadric> configured;
  /** \brief The refitted model parts (world), index-aligned with model.parts; wildcard parts keep the configured pose.
    */
  std::vector<Superquadric> refitted;
  /** \brief Per model part: refit RMS radial distance (reliable parts) or pole displacement (unreliable); -1 for
    * wildcards. */
  std::vector<double> part_error;
  /** \brief Per model part: the free-space violating fraction of the refitted part; -1 when not judged (wildcard, no
    * FreeSpaceCheck, too few observed samples, or the part failed before). */
  std::vector<double> part_free_space;
  /** \brief The whole object's free-space fraction: violating over observed samples, summed over the judged parts (-1
    * when none was judged). */
  double free_space {-1.0};
  /** \brief The angle (radians) between the model's up axis, turned by the refitted central part's pose, and the
    * support plane's normal; -1 when not measured (no up axis in the model, no support normal, or rejected before). */
  double up_angle {-1.0};
  /** \brief The object pose: the refitted central part's pose. */
  Eigen::Isometry3d pose {Eigen::Isometry3d::Identity ()};

  bool accepted () const { return stage == VerificationStage::ACCEPTED; }
};

/** \brief Interpretation verification (Krivic & Solina 2004, Sec. 2.6) for one object model over one scene.
  *
  * Steps, cheapest first: the size threshold P; the configuration of the model from the matched parts' main
  * axes (Eq. 3), joint by joint from the central part, with each matched part's centre checked against the
  * configured one; the angle between the main axes of rigidly joined matched parts against the model's
  * (max_rigid_angle); the model's flexible-joint limits where given; a pose-only refit (size and shape fixed,
  * Eq. 4) of each matched model part to the points of its region, rejected when the RMS radial distance exceeds
  * E for reliable parts, or when a pole moves more than D_i for parts listed in max_pole_displacement; and, beyond
  * the paper, with a FreeSpaceCheck, each refitted part against the free space the sensor saw (a part the sensor
  * looked through is not there; VerificationOptions::max_free_space_fraction).
  *
  * Regions are the labelled range points of the matched scene part (setRegions()); without them the points are
  * taken on a regular parameter grid of the scene superquadric's own surface (the whole closed surface, not
  * what a sensor would see).
  */
class InterpretationVerifier
{
  // verify () and checkStructure () are const but remember refits, rejections and sampled surfaces: not for
  // concurrent use of one object.
public:
  /** \brief Set the object model (validated, see loadObjectModel()). */
  void setModel (const ObjectModel &model);
  /** \brief Get the object model. */
  const ObjectModel &getModel () const { return model_; }

  /** \brief Set the scene parts (the same vector the search matches against). */
  void setSceneParts (const std::vector<SuperquadricPart> &parts);
  /** \brief Get the scene parts. */
  const std::vector<SuperquadricPart> &getSceneParts () const { return scene_; }

  /** \brief Set per scene part (index-aligned) the range points of its region; an empty vector (the default)
    * means "sample the scene superquadric's surface" for every part. */
  void setRegions (const std::vector<Eigen::Matrix3Xd> &regions);
  /** \brief Get the regions (empty: surface points are used). */
  const std::vector<Eigen::Matrix3Xd> &getRegions () const { return regions_; }

  /** \brief The support plane's unit normal, pointing up (findSupportPlane()): with a model up axis
    * (VerificationParameters::up_axis), interpretations whose up axis is tilted from it by more than the limit fail
    * (VerificationStage::SUPPORT). Without one (the default, or after clearSupportNormal()) nothing is checked.
    * A normal that is not finite or is zero is ignored (cleared). */
  void setSupportNormal (const Eigen::Vector3d &normal);
  /** \brief Forget the support normal (no up-axis check). */
  void clearSupportNormal ();
  /** \brief Set the free-space reasoning over the scene's range image (null, the default: no free-space check).
    * Shared, read only: several verifiers (one per model) may use one. */
  void setFreeSpaceCheck (const std::shared_ptr<const FreeSpaceCheck> &check);
  /** \brief Get the free-space check (may be null). */
  const std::shared_ptr<const FreeSpaceCheck> &getFreeSpaceCheck () const { return free_space_; }

  /** \brief Set the options. */
  void setOptions (const VerificationOptions &options);
  /** \brief Get the options. */
  const VerificationOptions &getOptions () const { return options_; }

  /** \brief Verify an interpretation.
    * \param[in] assignment per model part (index-aligned with model.parts): the matched scene part index or -1
    * (wildcard)
    */
  VerificationResult
  verify (const std::vector<int> &assignment) const;

  /** \brief Only the structural steps (configuration, rigid joints, joint limits) for a partial or complete
    * interpretation; accepted when the central part is a wildcard (nothing can be configured). Used by the search
    * to verify while it descends. */
  VerificationResult
  checkStructure (const std::vector<int> &assignment) const;

  /** \brief The configured model (Eq. 3) for an interpretation, without any check; the central part must be
    * matched (otherwise the model is placed at the origin). */
  std::vector<Superquadric>
  configure (const std::vector<int> &assignment) const;

  /** \brief Matched parts joined to the central part through matched joints, the central part included (0 when
    * the central part is a wildcard or the assignment does not cover the model); checked against
    * VerificationParameters::min_connected_matches.
    * \param[in] assignment scene part index per model part, -1 = wildcard */
  int
  connectedMatches (const std::vector<int> &assignment) const;

  /** \brief As connectedMatches(), but a joint seen open (VerificationOptions::open_joint_samples) does not join:
    * the matches reached through matched joints whose gap the sensor did not see through. Equal to
    * connectedMatches() when the check is off or has nothing to judge (no regions or no FreeSpaceCheck).
    * \param[in] assignment scene part index per model part, -1 = wildcard
    * \param[out] open_joint the first joint found open (index into the model's joints), -1 when none */
  int
  closedConnectedMatches (const std::vector<int> &assignment, int &open_joint) const;

  /** \brief True when joint \a joint (an index into the model's joints) is seen open in \a assignment
    * (VerificationOptions::open_joint_samples); false when the check is off or cannot judge (a wildcard at either
    * end, no regions, no FreeSpaceCheck). */
  bool
  jointSeenOpen (int joint, const std::vector<int> &assignment) const;

private:
  static constexpr std::size_t kMaxCachedRejections = 200000;
  VerificationResult verifyUncached (const std::vector<int> &assignment) const;
  SuperquadricFitter refitter () const;
  bool refitPart (int part, const std::vector<int> &assignment, const SuperquadricFitter &fitter,
                  VerificationResult &result, double &normalised, FreeSpaceCounts &judged) const;
  // Where the configured model puts a joint (the parent's end of it).
  Eigen::Vector3d jointPoint (int joint, const std::vector<Superquadric> &configured) const;
  FitResult refit (int part, int scene_index, const Eigen::Matrix3Xd &points, const Superquadric &initial,
                   const SuperquadricFitter &fitter) const;
  bool checkStructureInto (const std::vector<int> &assignment, VerificationResult &result) const;
  // VerificationOptions::max_unseen_free_space_fraction: true when every pose tried for the wildcard child of the
  // joint lies where the sensor saw through; \a least gets the least violating fraction over those poses.
  bool wildcardSeenThrough (int joint, const std::vector<int> &assignment, const std::vector<Superquadric> &placed,
                            double &least) const;
  bool wildcardSeenThroughUncached (const Joint &to_parent, const Superquadric &parent, int part, double &least) const;
  // The first joint (model order) from \a part to a matched child, or -1: the child a wildcard is turned towards.
  int firstMatchedChildJoint (int part, const std::vector<int> &assignment) const;
  const Eigen::Matrix3Xd &regionPoints (int scene_index) const;
  Eigen::Matrix3Xd refitPoints (int scene_index) const;
  void forgetInterpretations (); // everything remembered per interpretation or (part, scene part) pair
  Eigen::Matrix3d alignedRotation (int part, int scene_index) const; // the scene part's rotation, the model part's
                                                                     // main axis turned onto the scene part's
  double freeSpaceFraction (int part, int scene_index, const Superquadric &refitted, FreeSpaceCounts &counts) const;
  // What the sensor saw along the rays to model part \a part's surface samples (local_samples_, drawn on first use)
  // placed at (rotation, translation), with \a margin.
  FreeSpaceCounts freeSpaceAt (int part, const Eigen::Matrix3d &rotation, const Eigen::Vector3d &translation,
                               double margin) const;

  ObjectModel model_;
  std::vector<SuperquadricPart> scene_;
  std::vector<Eigen::Vector3d> scene_axis_; // per scene part: unit main (minimal-inertia) axis, world
  std::vector<int> scene_axis_index_;       // per scene part: its local index
  std::vector<Eigen::Matrix3Xd> regions_;
  mutable std::vector<Eigen::Matrix3Xd> sampled_;
  mutable std::vector<bool> sampled_ready_;
  VerificationOptions options_;
  std::shared_ptr<const FreeSpaceCheck> free_space_;
  std::optional<Eigen::Vector3d> support_normal_;
  int countConnected (const std::vector<int> &assignment, bool closed_only, int &open_joint) const;
  bool jointOpen (int joint, const std::vector<int> &assignment, const std::vector<Superquadric> &configured) const;
  mutable std::vector<std::vector<SurfaceSample>> local_samples_; // per model part, at the identity pose
  /** \brief Values remembered per (model part, scene part) and exact pose, at most 64 poses per pair. */
  template <typename T>
  class PoseCache
  {
  public:
    const T *
    find (int part, int scene_index, const Superquadric &pose) const
    {
      const auto it = entries_.find ({part, scene_index});
      if (it != entries_.end ())
        for (const Entry &e : it->second)
          if (e.translation == pose.getTranslation () && e.rotation == pose.getRotation ())
            return &e.value;
      return nullptr;
    }
    void
    insert (int part, int scene_index, const Superquadric &pose, const T &value)
    {
      auto &list = entries_[{part, scene_index}];
      if (list.size () < 64)
        list.push_back ({pose.getTranslation (), pose.getRotation (), value});
    }
    void clear () { entries_.clear (); }

  private:
    struct Entry
    {
      Eigen::Vector3d translation;
      Eigen::Matrix3d rotation;
      T value;
    };
    std::map<std::pair<int, int>, std::vector<Entry>> entries_;
  };
  mutable PoseCache<FreeSpaceCounts> free_space_cache_; // by refitted pose
  struct UnseenVerdict
  {
    bool seen_through;
    double least;
  };
  mutable PoseCache<UnseenVerdict> unseen_cache_; // by (wildcard, its parent's scene part) and the parent's pose
  mutable PoseCache<FitResult> refit_cache_;            // by initial (configured) pose
  // Rejections by assignment (verification is a pure function of it): the searches run again after a detection
  // revisit the same interpretations. Only the stage and the reason are kept.
  struct Rejection
  {
    VerificationStage stage;
    std::string reason;
  };
  mutable std::map<std::vector<int>, Rejection> rejected_cache_, structure_cache_;
  // Derived from the model.
  int central_ {-1};
  std::vector<int> parent_joint_;             // per part: index into model_.joints, -1 for the central part
  std::vector<std::vector<int>> child_joints_; // per part: joints whose parent it is
  std::vector<int> main_axis_;                  // per part: local index of the minimal-inertia axis
  std::vector<int> joint_parent_, joint_child_; // per joint: part indices
};

} // namespace superquadric
} // namespace pcl
