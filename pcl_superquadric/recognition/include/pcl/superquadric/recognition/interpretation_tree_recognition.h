/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/recognition/interpretation_tree_search.h>
#include <pcl/superquadric/recognition/interpretation_verification.h>
#include <pcl/superquadric/common/math_utils.h>
#include <pcl/superquadric/common/object_model.h>
#include <pcl/superquadric/recognition/scene_part_grouping.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief One match of an accepted interpretation: a model part and the scene part's label, or none (wildcard). */
struct PartMatch
{
  std::string model_part;
  /** \brief Scene part label; empty for a wildcard match. For a group of scene parts (setPartGrouping()) the smallest
    * of its members' labels. */
  std::optional<std::uint32_t> scene_label;
  /** \brief The labels of the scene parts the match covers, ascending: scene_label alone, or a group's members; empty
    * for a wildcard. */
  std::vector<std::uint32_t> scene_labels;
};

/** \brief An accepted (verified) interpretation. */
struct RecognitionHypothesis
{
  /** \brief The model's name and its index in setObjectModels(). */
  std::string model_name;
  int model_index {0};
  /** \brief Real matches minus the mean normalised refit error (see VerificationResult::score). */
  double score {0.0};
  /** \brief Real (non-wildcard) matches (VerificationResult::real_matches). */
  int real_matches {0};
  /** \brief One per model part, in the model's part order. */
  std::vector<PartMatch> matches;
  /** \brief Object pose: local-to-world transform of the (refitted) central part. */
  Eigen::Matrix4d pose {Eigen::Matrix4d::Identity ()};
  /** \brief The refitted model parts in world coordinates, in the model's part order (wildcards: as configured). */
  std::vector<Superquadric> parts;
  /** \brief Per part: refit error (RMS radial distance or pole displacement, see VerificationResult); -1 = wildcard. */
  std::vector<double> part_errors;
  /** \brief Per part: the free-space violating fraction of the refitted part (VerificationResult::part_free_space); -1
    * = not judged. */
  std::vector<double> part_free_space;
  /** \brief The whole object's free-space fraction (VerificationResult::free_space); -1 = not judged. */
  double free_space {-1.0};
  /** \brief The up axis' angle (radians) to the support plane's normal (VerificationResult::up_angle); -1 = not
    * measured. */
  double up_angle {-1.0};
};

/** \brief Part-level recognition of articulated objects with interpretation trees (Krivic & Solina, CVIU 2004).
  *
  * Usage, in the spirit of PCL's recognition classes:
  * \code
  * InterpretationTreeRecognition recognition;
  * recognition.setObjectModels ({figurine});
  * recognition.setSceneParts (parts);             // e.g. loadSuperquadricPCD (...)
  * recognition.setInputCloud (labelled_scan);     // optional: labelled range image for the refit
  * std::vector<RecognitionHypothesis> detections;
  * recognition.recognize (detections);
  * \endcode
  *
  * Several models and several instances: one interpretation-tree search per model (each with its own pruning
  * bound), sharing the arbitration: the best verified interpretation over all models is accepted, its scene
  * parts are taken out of the scene, and the searches whose best interpretation used any of those parts are
  * run again; until no search finds anything or setMaxDetections() is reached. So two accepted hypotheses
  * never share a scene part, and a better one always wins. Deterministic. Beyond the paper, with
  * setPartGrouping(), touching scene parts that one superquadric explains are matched as one part too.
  *
  * Units: the scene parts (and range image) must be in the models' units (the simulator and the bundled models
  * use mm).
  */
class InterpretationTreeRecognition
{
public:
  using LabelledCloud = pcl::PointCloud<pcl::PointXYZL>;

  /** \brief Set the object models (validated, see loadObjectModel()). */
  void setObjectModels (const std::vector<ObjectModel> &models) { models_ = models; }
  /** \brief Get the object models. */
  const std::vector<ObjectModel> &getObjectModels () const { return models_; }

  /** \brief Set the scene parts; each part's label must be unique (and match the range image's labels). */
  void setSceneParts (const std::vector<SuperquadricPart> &parts) { scene_ = parts; }
  /** \brief Get the scene parts. */
  const std::vector<SuperquadricPart> &getSceneParts () const { return scene_; }

  /** \brief Set the labelled range image used by verification: each point's label names its scene part (NaN
    * points are skipped). Without it verification samples each scene superquadric's surface. When it is organized
    * (a range image: one viewpoint), its points and sensor_origin_ (a PCD's VIEWPOINT) also give the free-space
    * check (VerificationOptions::max_free_space_fraction): keep the sensor pose when the cloud is written and read. */
  void setInputCloud (const LabelledCloud::ConstPtr &cloud) { cloud_ = cloud; }
  /** \brief Get the labelled range image (may be null). */
  const LabelledCloud::ConstPtr &getInputCloud () const { return cloud_; }

  /** \brief Set the search options (best-first, object-size bound, limits). */
  void setSearchOptions (const SearchOptions &options) { search_options_ = options; }
  /** \brief Get the search options. */
  const SearchOptions &getSearchOptions () const { return search_options_; }

  /** \brief Set the verification options. */
  void setVerificationOptions (const VerificationOptions &options) { verification_options_ = options; }
  /** \brief Get the verification options. */
  const VerificationOptions &getVerificationOptions () const { return verification_options_; }

  /** \brief Also match groups of touching scene parts that one superquadric explains (groupAdjacentParts()): a model
    * part may then match a part the segmentation split in two or more pieces (a torso covered by plane strips).
    * Needs the organized labelled range image (setInputCloud()); without it there are no groups (with a warning
    * when grouping was asked for with setPartGrouping (true)). A group competes with its members (no
    * interpretation or two detections use a part twice); its match reports all its members' labels
    * (PartMatch::scene_labels). On by default (pcl_sq_recognize's default too).
    * \param[in] enable true to group */
  void
  setPartGrouping (bool enable)
  {
    group_parts_ = enable;
    group_parts_asked_ = enable;
  }
  /** \brief Get whether groups of scene parts are matched. */
  bool getPartGrouping () const { return group_parts_; }

  /** \brief Set the options of the part grouping (setPartGrouping()). */
  void setPartGroupingOptions (const PartGroupingOptions &options) { grouping_options_ = options; }
  /** \brief Get the options of the part grouping. */
  const PartGroupingOptions &getPartGroupingOptions () const { return grouping_options_; }

  /** \brief After recognize (): the groups of scene parts that were matched alongside the single parts (empty
    * without setPartGrouping()); each group's part carries the internal label the search trace shows for it
    * (above every scene label). */
  const std::vector<ScenePartGroup> &getPartGroups () const { return groups_; }

  /** \brief Set the support plane's normal (pointing up, away from the plane the objects rest on), for models
    * with an up axis (VerificationParameters::up_axis). Unset (the default), recognize() takes the scene's support
    * plane (findSupportPlane(): its largest plane part, holding at least a fifth of the points) and checks nothing
    * when there is none. A normal that is not finite or is zero clears it. */
  void setSupportNormal (const Eigen::Vector3d &normal) { support_normal_ = unitDirection (normal); }
  /** \brief Forget the normal set by setSupportNormal() (the scene's support plane is used). */
  void clearSupportNormal () { support_normal_.reset (); }
  /** \brief Get the normal set by setSupportNormal(), if any. */
  const std::optional<Eigen::Vector3d> &getSupportNormal () const { return support_normal_; }
  /** \brief After recognize (): whether a support normal was used (set, or found in the scene), and which. */
  bool foundSupport (Eigen::Vector3d &normal) const
  {
    if (used_support_normal_)
      normal = *used_support_normal_;
    return used_support_normal_.has_value ();
  }

  /** \brief Set the largest number of accepted hypotheses.
    * \param[in] max_detections default 16; >= 1 (pcl_sq_recognize -max_detections) */
  void setMaxDetections (int max_detections) { max_detections_ = max_detections; }
  /** \brief Get the largest number of accepted hypotheses. */
  int getMaxDetections () const { return max_detections_; }

  /** \brief Set a callback that receives the search trace.
    * \param[in] callback called for every interpretation tried, verified or rejected (with the stage and reason)
    * \param[in] with_inconsistent also call it for every inconsistent match (default false) */
  void
  setTraceCallback (const SearchTraceCallback &callback, bool with_inconsistent = false)
  {
    trace_ = callback;
    trace_inconsistent_ = with_inconsistent;
  }
  /** \brief Get the trace callback. */
  const SearchTraceCallback &getTraceCallback () const { return trace_; }

  /** \brief Recognise the models in the scene.
    * \param[out] hypotheses accepted hypotheses, best first
    * \return false (with PCL_ERROR) on unusable input: no models, duplicate scene labels; an empty scene or
    * one without usable parts gives true and no hypotheses (with a warning)
    */
  bool
  recognize (std::vector<RecognitionHypothesis> &hypotheses);

  /** \brief After recognize (): the search-tree nodes expanded over all searches. */
  std::uint64_t getNodesExpanded () const { return nodes_; }
  /** \brief After recognize (): the interpretations verified over all searches. */
  std::uint64_t getVerifications () const { return verifications_; }

private:
  /** \brief Appends the groups of touching scene parts to the searched scene, their members and their regions. */
  void appendPartGroups (std::vector<SuperquadricPart> &scene, std::vector<std::vector<int>> &members,
                         std::vector<Eigen::Matrix3Xd> &regions);

  std::vector<ObjectModel> models_;
  std::vector<SuperquadricPart> scene_;
  LabelledCloud::ConstPtr cloud_;
  SearchOptions search_options_;
  VerificationOptions verification_options_;
  int max_detections_ {16};
  bool group_parts_ {true};
  bool group_parts_asked_ {false}; // setPartGrouping (true): warn when there is no range image to group on
  PartGroupingOptions grouping_options_;
  std::vector<ScenePartGroup> groups_;
  std::optional<Eigen::Vector3d> support_normal_;      // setSupportNormal()
  std::optional<Eigen::Vector3d> used_support_normal_; // the last recognize()'s
  SearchTraceCallback trace_;
  bool trace_inconsistent_ {false};
  std::uint64_t nodes_ {0};
  std::uint64_t verifications_ {0};
};

} // namespace superquadric
} // namespace pcl
