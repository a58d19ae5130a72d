/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/recognition/interpretation_verification.h>
#include <pcl/superquadric/common/object_model.h>
#include <pcl/superquadric/common/superquadric_part.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief One labelled example for learning a model's constraints: the recovered parts of a scan (a
  * segmentation, or ground-truth superquadrics), the scan's points labelled with the recovered parts, and for
  * every point the model part it truly belongs to.
  *
  * \c cloud and \c truth are index-aligned; points with a non-finite coordinate are ignored. A recovered part
  * owns the points whose label equals its label. Several model instances in one scan are several examples
  * (same parts and cloud, different truth).
  */
struct LearningExample
{
  /** Recovered parts (SuperquadricPart::label must be unique; planes are never assigned). */
  std::vector<SuperquadricPart> parts;
  /** The scan's points, label = the recovered part they belong to (0 = none). */
  pcl::PointCloud<pcl::PointXYZL>::ConstPtr cloud;
  /** Per point of \c cloud: the index of the model part it belongs to in ObjectModel::parts, or -1. */
  std::vector<int> truth;
  /** Free text naming the example in the report (e.g. the scan's file name). */
  std::string name;
};

/** \brief Per point model-part indices from a scanner label field (pcl_sq_synth: object o, part p has label
  * 100 o + p + 1; everything else, background included, gives -1).
  * \param[in] labels the scan's ground-truth label per point
  * \param[in] object the object index o of the model instance
  * \param[in] parts the number of model parts
  */
std::vector<int>
truthFromScannerLabels (const std::vector<std::uint32_t> &labels, int object, int parts);

/** \brief Tunables of ModelLearning (defaults documented per member). */
struct LearningOptions
{
  /** Assignment: a recovered superquadric goes to the model part that holds the most of its points, when that
    * part holds at least this fraction of them (points of no model part count against it). */
  double min_overlap {0.5};
  /** Assignment: recovered parts with fewer points than this are ignored (the recognition's verification needs
    * as many; VerificationOptions::min_region_points). */
  int min_points {12};
  /** Assignment: a recovered superquadric whose centre lies farther from the centroid of its points than this many
    * times their RMS distance from that centroid is ignored (0 = no such test): a superquadric fitted to a
    * near-flat patch can be metres across with its centre far from the patch, and describes no part. */
  double max_centre_offset {2.0};
  /** Interval margin M: an observed range [lo, hi] becomes [lo (1 - M), hi (1 + M)] (every quantity is >= 0), and the
    * thresholds E and D_i the largest observed value times 1 + M. */
  double margin {0.2};
  /** With learn_verification: the score margin written into the model (VerificationParameters::score_margin, in
    * [0, 1]; 1, the default, writes none). Wider limits (a larger margin) let a true object through that was just
    * outside them, and more accidental arrangements as well; a score margin then makes an interpretation of only P
    * parts fit within that fraction of its limits on average, and a learned model no longer recognises every
    * example of its own seen with only P parts. data/models/figurine_segmented.json is learned with margin 0.4 and
    * score margin 0.5 (README, "Score threshold", has both on five sets; the people keep the defaults). */
  double score_margin {1.0};
  /** With learn_verification: the open-joint sample count written into the model
    * (VerificationParameters::open_joint_samples; 0, the default, writes none). data/models/figurine_segmented.json
    * is learned with 3 (README, "Open joints"; the people keep the default: on them it cost detections). */
  int open_joint_samples {0};
  /** Outliers: floor (trim x n) of the n observations are dropped on each side before taking [lo, hi] (0.05
    * drops nothing below 20 observations, one on each side from 20 to 39, ...). */
  double trim {0.05};
  /** Far outliers: with at least 4 observations, values whose logarithm lies more than this many robust
    * standard deviations (1.4826 x the median absolute deviation of the logarithms) from the median logarithm,
    * and that differ from the median by more than a factor 10, are dropped before trimming; 0 keeps all.
    * Segmentations produce wild superquadrics (a near-flat patch fitted with one metres across) that a part's
    * majority of points still assigns to it. */
  double outlier_factor {3.0};
  /** A quantity observed fewer times than this keeps the input model's interval (and is reported as such). */
  int min_observations {3};
  /** P: this quantile (the value at index floor (q (n - 1)) of the sorted counts) of the number of model parts
    * recovered per example, so that P lets about 1 - q of the examples through... */
  double p_quantile {0.1};
  /** ... but never below this (nor above the number of parts). */
  int min_real_matches {3};
  /** P_c (VerificationParameters::min_connected_matches): the same p_quantile, over the examples whose central
    * part is recovered, of the number of recovered parts joined to it through recovered joints, at most P - 1 (one
    * of P matches may hang below a wildcard: an upper and a lower limb recovered as one part are matched as the
    * lower); false writes 0 (not checked, the paper's verification). */
  bool learn_min_connected {true};
  /** Learn E and D_i from the pose-only refit of the correctly assigned parts (InterpretationVerifier with P = 1
    * and E, D_i open); false keeps the input's verification parameters. */
  bool learn_verification {true};
  /** The verification options the recognition will use: the correct interpretation of an example gives E and D_i
    * observations only when it passes the structural checks (configuration within centre_tolerance_factor, the
    * model's rigid-joint angle and joint limits), as the recognition refits nothing else. */
  VerificationOptions verification;
  /** Constraint set: false learns exactly the constraints the input model has (its T_i, the paper's choice per
    * part) plus V for parts without one; true also adds size S and shape H for every part and a distance D to
    * the joint parent where the parent comes earlier in the search order. */
  bool all_constraints {false};
  /** With learn_verification, beyond the paper: learn the model's up axis (VerificationParameters::up_axis and
    * max_up_angle). In every verified example whose parts have a support plane (findSupportPlane()), the plane's
    * normal is taken into the refitted central part's frame; the up axis is their mean direction, and the limit the
    * trimmed largest angle of an example's normal to it times 1 + margin (at most 180 degrees). Objects seen in
    * every orientation learn a limit that checks nothing. False (the default) writes none and keeps the input's. */
  bool learn_up_axis {false};
};

/** \brief What was learned for one quantity of one part. */
struct LearnedQuantity
{
  /** E.g. "volume", "extended_volume", "size a'_1", "shape e'_2", "distance to torso", "E", "D". */
  std::string what;
  /** Observations used (before trimming). */
  int observations {0};
  /** Far outliers dropped (see LearningOptions::outlier_factor). */
  int outliers {0};
  /** Observed range after dropping the far outliers and trimming (valid when learned). */
  double observed_min {0.0};
  double observed_max {0.0};
  /** The written interval (or the threshold in max for E and D; min = 0). */
  Interval written;
  /** False: too few observations, the input model's value is kept. */
  bool learned {false};
  /** False: neither learned nor in the input model (the constraint is left out). */
  bool constrained {true};
};

/** \brief Learning report for one model part. */
struct PartLearningReport
{
  std::string part;
  /** Examples in which a recovered part was assigned to it (its representative). */
  int recovered {0};
  /** Further recovered parts assigned to it (over-segmentation), summed over the examples. */
  int extra {0};
  /** Recovered parts that would have been assigned to it but for LearningOptions::max_centre_offset. */
  int off_centre {0};
  std::vector<LearnedQuantity> quantities;
};

/** \brief Learning report for a whole run. */
struct LearningReport
{
  int examples {0};
  /** Per example: the number of model parts recovered. */
  std::vector<int> recovered_per_example;
  /** Per example: the recovered parts joined to the recovered central part through recovered joints (-1 when the
    * central part is not recovered; such examples do not count for P_c). */
  std::vector<int> connected_per_example;
  /** Examples whose (structurally consistent part of the) correct interpretation was refitted (gave E / D
    * observations). */
  int verified_examples {0};
  std::vector<PartLearningReport> parts;
  /** With LearningOptions::learn_up_axis: the examples that gave an up-axis observation, the learned axis (in the
    * central part's frame) and the angle quantity ("up angle", degrees). */
  int up_observations {0};
  Eigen::Vector3d up_axis {Eigen::Vector3d::Zero ()};
  LearnedQuantity up_angle;
  /** P as written, and whether it was learned. */
  int min_real_matches {0};
  bool min_real_matches_learned {false};
  /** P_c as written (0 = not checked). */
  int min_connected_matches {0};
};

/** \brief Learns an object model's match constraints (V, V', S, H, D; Sec. 2.5 of Krivic & Solina 2004) and
  * verification parameters (P, E, D_i; Sec. 2.6) from labelled example scans, as the paper set its Table 3 "on
  * the basis of thirty superquadric reconstructions".
  *
  * Rule, per example: every recovered superquadric (planes excluded) with at least \c min_points points and its
  * centre within \c max_centre_offset RMS radii of its points' centroid goes to the model part that holds the most
  * of its points (ties: the lower part index), when that part holds at least \c min_overlap of them. A model part's representative is its assigned part with the most points of it
  * (ties: the lower scene index); the other assigned parts count as over-segmentation. The representatives give
  * the observations, computed with the functions the recognition matches with (part_match_constraints.h):
  * volume, the inertia-ordered sizes and shapes, the extended-volume sum over the matchable scene parts within
  * the input's S_i (observed for V' when the part has neighbours there, else for V, as the matcher applies
  * them), and the distances between representatives' centres for the D_ij constraints. With
  * \c learn_verification the representatives form the interpretation that is verified (InterpretationVerifier
  * with the range points of each recovered part, P, P_c, E and D_i open, the structural checks as the recognition
  * runs them): from the central part (which must be recovered), each representative in search order joins it
  * when the interpretation still passes the structural checks, and the pose-only refit of that interpretation
  * gives the observations: the refit errors of parts without D_i for E, the pole displacements for D_i.
  *
  * Intervals: the observed values, far outliers (\c outlier_factor, on a log scale) and \c trim of each tail
  * dropped, widened by the relative \c margin; thresholds
  * E and D_i: the trimmed maximum times (1 + margin), and the score margin \c score_margin. P: the \c p_quantile of the per-example number of
  * recovered model parts, within [min_real_matches, number of parts]. P_c (\c learn_min_connected): the same
  * quantile, over the examples whose central part is recovered, of the recovered parts joined to it through
  * recovered joints, at most P - 1 (0, not checked, when P = 1). A quantity with fewer than
  * \c min_observations observations keeps the input's value; S_i and the rigid-joint angle are kept.
  * Deterministic, and independent of the order of the examples (observations are sorted).
  */
class ModelLearning
{
public:
  /** \brief Set the model to learn for (validated, see loadObjectModel()); it also supplies every value that
    * cannot be learned. */
  void setInputModel (const ObjectModel &model) { model_ = model; }
  /** \brief Get the input model. */
  const ObjectModel &getInputModel () const { return model_; }

  /** \brief Set the options. */
  void setOptions (const LearningOptions &options) { options_ = options; }
  /** \brief Get the options. */
  const LearningOptions &getOptions () const { return options_; }

  /** \brief The model part index (in ObjectModel::parts) each recovered part of an example is assigned to, or
    * -1 (index-aligned with example.parts); see the class comment for the rule.
    * \param[in] example the example
    * \param[out] assignment per recovered part
    * \return false (PCL_ERROR) on an unusable example (no cloud, truth not index-aligned, an index out of range,
    * duplicate part labels)
    */
  bool
  assign (const LearningExample &example, std::vector<int> &assignment) const;

  /** \brief Learn from the examples.
    * \param[in] examples the labelled examples (at least one)
    * \param[out] learned the input model with the learned constraints and verification parameters
    * \param[out] report what was observed and written per part
    * \return false (PCL_ERROR, \a learned unchanged) on unusable input: no examples, a bad example, options out
    * of range (margin < 0, min_overlap outside (0, 1], trim outside [0, 0.5), p_quantile or score_margin outside
    * [0, 1], open_joint_samples outside [0, 1000])
    */
  bool
  learn (const std::vector<LearningExample> &examples, ObjectModel &learned, LearningReport &report) const;

private:
  ObjectModel model_;
  LearningOptions options_;
};

/** \brief The report as human-readable lines (one per part quantity, then P). */
std::string
toText (const LearningReport &report);

} // namespace superquadric
} // namespace pcl
