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

/** \brief Tunables of the verification that the paper leaves open (defaults documented per member). */
struct VerificationOptions
{
  /** Configuration check: a matched scene part's centre may lie at most this factor times the model part's
    * largest semi-axis away from the centre the configured model gives that part. */
  double centre_tolerance_factor {1.0};
  /** Unseen wildcards (beyond the paper; only with a FreeSpaceCheck): a wildcard hanging from a matched part is
    * hidden or missing from the view, so somewhere it could hang must be out of sight. The interpretation fails
    * (FREE_SPACE) when every pose tried for it puts more than this fraction of its observed surface samples facing
    * the sensor where the sensor saw through. Poses tried: the wildcard's joint on its refitted parent, the part
    * pointing from the parent's centre through the joint first, then turned about it in 64 directions (those that
    * put its centre inside the parent are no poses). The margin is the configuration's tolerance
    * (centre_tolerance_factor times the wildcard's largest semi-axis: a configured joint may be that far off), and a
    * pose with fewer than min_free_space_samples observed samples is out of sight. At 0.3 it changes two
    * detections of the five figurine sets' 430 scans, one of them a false positive removed (README, "Unseen
    * wildcards"). 1 or more turns the check off. */
  double max_unseen_free_space_fraction {0.3};
  /** Refit: at most this many points of a region are used (an evenly strided subset, deterministic). */
  int max_region_points {200};
  /** Without a range image: about this many points on a regular (eta, omega) grid of the scene superquadric. */
  int surface_samples {300};
  /** Refit: fewer points than this and the matched part fails with NO_POINTS. */
  int min_region_points {12};
  /** Levenberg-Marquardt iterations of each pose-only refit. */
  int refit_iterations {20};
  /** Free space (only with a FreeSpaceCheck: InterpretationTreeRecognition makes one from an organized input cloud
    * and its sensor origin): a refitted matched part fails when more than this fraction of its observed surface
    * samples facing the sensor lie nearer than what the sensor saw along their rays by more than the margin (the
    * sensor looked through the part). 1 or more turns the check off. A rejected part is a wildcard in the next
    * interpretation, so a strict value costs a match, not the object, except for one-part models. On the benchmark
    * sets' ground-truth parts (Table 3 model, labelled scans) 99% of the parts of the accepted detections stay at
    * or under 0.11 (median 0); README, "Free space", has what stricter values do end to end. */
  double max_free_space_fraction {0.3};
  /** Free space, the whole object (beyond the paper): an interpretation fails when more than this fraction of the
    * observed surface samples of all its judged parts together (VerificationResult::free_space) lie in seen free
    * space. A part may be partial and is allowed max_free_space_fraction on its own; an object made of several
    * parts that each stand a little beside their data (clutter arranged like the model) is not a view of it. On the
    * benchmark and held-out sets' segmentations the accepted true detections pool at most 0.13 (all but one at or
    * under 0.08), clutter assemblies 0.07 to 0.22; README, "Free space of the whole object". Judged only with two
    * or more judged parts (one is the part check's). 1 or more turns it off. */
  double max_object_free_space_fraction {0.1};
  /** Score threshold, relative to the size threshold P (VerificationParameters::min_real_matches; beyond the
    * paper): an interpretation fails when its score (VerificationResult::score: real matches minus their mean
    * normalised refit error, each error in [0, 1]) is below P - M. At M = 0.5 an interpretation of only P parts must
    * fit on average within half of its limits (E, D_i), while one more part pays for any error. Applied only to
    * models with more parts than P (a one-part model is left to E and D_i). M = 1 turns it off: every
    * interpretation of P or more parts scores above P - 1. Unset (the default), M is the model's
    * (VerificationParameters::score_margin: 1 in a model file without one, such as the paper's Table 3 and 4 model;
    * ModelLearning writes LearningOptions::score_margin, 0.5 in data/models/figurine_segmented.json next to limits
    * widened by 0.4, README "Score threshold"); set, it overrides the model's. Range [0, 1]. */
  std::optional<double> score_margin;
  /** \brief The score margin M used for \a model: score_margin when set, else the model's. */
  double scoreMargin (const VerificationParameters &model) const { return score_margin.value_or (model.score_margin); }
  /** \brief True when either free-space check (a part's, the whole object's) is on: only then are the refitted
    * parts judged against free space. */
  bool judgesFreeSpace () const { return max_free_space_fraction < 1.0 || max_object_free_space_fraction < 1.0; }
  /** Free space: the margin is this factor times the part's smallest semi-axis (so it scales with the model:
    * millimetres for the figurine, centimetres for a person in metres), and at least the spread of the ranges the
    * sensor saw around the ray (FreeSpaceCheck::evaluate: its noise and depth steps, and silhouettes). */
  double free_space_margin_factor {0.5};
  /** Free space: samples per model part (uniform by area over its closed surface, fixed seed; about half face the
    * sensor). */
  int free_space_samples {400};
  /** Free space: a part with fewer observed samples facing the sensor than this is not judged (mostly hidden, or
    * outside the image). */
  int min_free_space_samples {20};
  /** Open joints (beyond the paper; only with regions, a FreeSpaceCheck, and a model with P_c,
    * VerificationParameters::min_connected_matches): the parts of one object meet at their joints, or the gap
    * between them there is hidden (behind an occluder, in a shadow, or on the object's own unsegmented surface);
    * clutter set out like the model leaves gaps the sensor looked through. At each matched joint, where the
    * configured model (Eq. 3) puts it, the bridge from the parent's region point nearest the joint to the child's
    * is judged when it is longer than the smaller of the two model parts' smallest semi-axes: the joint is seen
    * open when at least this many of its samples (a fifth of that semi-axis apart) lie where the sensor saw
    * through (FreeSpaceCheck::evaluate, margin free_space_margin_factor times that semi-axis). A child across an
    * open joint, and everything below it, does not count towards P_c. 0 turns it off. Unset (the default), the
    * model's (VerificationParameters::open_joint_samples: 0 in a model file without one; 3 in
    * data/models/figurine_segmented.json); set, it overrides the model's. README, "Open joints". */
  std::optional<int> open_joint_samples;
  /** Support plane (beyond the paper): the largest angle (radians) between the model's up axis
    * (VerificationParameters::up_axis) in the scene and the support plane's normal. Unset (the default), the
    * model's max_up_angle; set, it overrides it (pi turns the check off). Range [0, pi]. */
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
  /** Why it was rejected (empty when accepted). */
  std::string reason;
  /** Real (non-wildcard) matches. */
  int real_matches {0};
  /** Score: real matches minus the mean normalised refit error of the matched model parts (error / E or pole
    * displacement / D_i, each in [0, 1]); in (real - 1, real]. */
  double score {0.0};
  /** The configured model (Eq. 3), index-aligned with model.parts. */
  std::vector<Superquadric> configured;
  /** The refitted model parts (world), index-aligned with model.parts; wildcard parts keep the configured pose. */
  std::vector<Superquadric> refitted;
  /** Per model part: refit RMS radial distance (reliable parts) or pole displacement (unreliable); -1 for
    * wildcards. */
  std::vector<double> part_error;
  /** Per model part: the free-space violating fraction of the refitted part; -1 when not judged (wildcard, no
    * FreeSpaceCheck, too few observed samples, or the part failed before). */
  std::vector<double> part_free_space;
  /** The whole object's free-space fraction: violating over observed samples, summed over the judged parts (-1
    * when none was judged). */
  double free_space {-1.0};
  /** The angle (radians) between the model's up axis, turned by the refitted central part's pose, and the support
    * plane's normal; -1 when not measured (no up axis in the model, no support normal, or rejected before). */
  double up_angle {-1.0};
  /** The object pose: the refitted central part's pose. */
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
  /** Values remembered per (model part, scene part) and exact pose, at most 64 poses per pair. */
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
  std::vector<int> main_axis_;
  std::vector<int> joint_parent_, joint_child_; // per joint: part indices                // per part: local index of the minimal-inertia axis
};

} // namespace superquadric
} // namespace pcl
