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
  /** \brief Recovered parts (SuperquadricPart::label must be unique; planes are never assigned). */
  std::vector<SuperquadricPart> parts;
  /** \brief The scan's points, label = the recovered part they belong to (0 = none). */
  pcl::PointCloud<pcl::PointXYZL>::ConstPtr cloud;
  /** \brief Per point of \c cloud: the index of the model part it belongs to in ObjectModel::parts, or -1. */
  std::vector<int> truth;
  /** \brief Free text naming the example in the report (e.g. the scan's file name). */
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

/** \brief Tunables of ModelLearning. Every member documents its default and range; the pcl_sq_learn_model option
  * of the same meaning is named where there is one (docs/learning.md#what-is-learned). */
struct LearningOptions
{
  /** \brief Assignment: a recovered superquadric goes to the model part that holds the most of its points, when
    * that part holds at least this fraction of them (points of no model part count against it). Default 0.5;
    * range (0, 1] (-min_overlap). */
  double min_overlap {0.5};
  /** \brief Assignment: recovered parts with fewer points than this are ignored (the recognition's verification
    * needs as many: VerificationOptions::min_region_points). Default 12; >= 1 (-min_points). */
  int min_points {12};
  /** \brief Assignment: a recovered superquadric whose centre lies farther from the centroid of its points than
    * this many times their RMS distance from that centroid is ignored: a superquadric fitted to a near-flat patch
    * can be far larger than the patch, with its centre far from it, and describes no part. Default 2.0; >= 0, 0 =
    * no such test (-max_centre_offset). */
  double max_centre_offset {2.0};
  /** \brief Interval margin M: an observed range [lo, hi] becomes [lo (1 - M), hi (1 + M)] (every quantity is
    * >= 0), and the thresholds E and D_i the largest observed value times 1 + M. Default 0.2; >= 0 (-margin). */
  double margin {0.2};
  /** \brief With learn_verification: the score margin written into the model (VerificationParameters::score_margin).
    * A larger \c margin lets through true objects that were just outside narrower limits, and more accidental
    * arrangements as well; a score margin then makes an interpretation of only P parts fit within that fraction of
    * its limits on average. Default 1 (writes none); range [0, 1] (-score_margin). See
    * docs/recognition.md#score-threshold. */
  double score_margin {1.0};
  /** \brief With learn_verification: the open-joint sample count written into the model
    * (VerificationParameters::open_joint_samples). Default 0 (writes none); range [0, 1000] (-open_joint). See
    * docs/recognition.md#open-joints. */
  int open_joint_samples {0};
  /** \brief Outliers: floor (trim x n) of the n observations are dropped on each side before taking [lo, hi] (0.05
    * drops nothing below 20 observations, one on each side from 20 to 39, ...). Default 0.05; range [0, 0.5)
    * (-trim). */
  double trim {0.05};
  /** \brief Far outliers: with at least 4 observations, values whose logarithm lies more than this many robust
    * standard deviations (1.4826 x the median absolute deviation of the logarithms) from the median logarithm, and
    * that differ from the median by more than a factor 10, are dropped before trimming (segmentations produce wild
    * superquadrics that a part's majority of points still assigns to it). Default 3.0; >= 0, 0 keeps all
    * (-outlier_factor). */
  double outlier_factor {3.0};
  /** \brief A quantity observed fewer times than this keeps the input model's interval (and is reported as such).
    * Default 3; >= 1 (-min_observations). */
  int min_observations {3};
  /** \brief P: this quantile (the value at index floor (q (n - 1)) of the sorted counts) of the number of model parts
    * recovered per example, so that P lets about 1 - q of the examples through. Default 0.1; range [0, 1]
    * (-p_quantile). */
  double p_quantile {0.1};
  /** \brief The smallest P written (P is also at most the number of parts). Default 3; >= 1 (-min_P). */
  int min_real_matches {3};
  /** \brief Learn P_c (VerificationParameters::min_connected_matches): the same p_quantile, over the examples whose
    * central part is recovered, of the number of recovered parts joined to it through recovered joints, at most
    * P - 1 (one of P matches may hang below a wildcard: an upper and a lower limb recovered as one part are matched
    * as the lower). false writes 0 (not checked, the paper's verification). Default true (-connected). */
  bool learn_min_connected {true};
  /** \brief Learn E and D_i from the pose-only refit of the correctly assigned parts (InterpretationVerifier with
    * P = 1 and E, D_i open); false keeps the input's verification parameters. Default true (-verification). */
  bool learn_verification {true};
  /** \brief The verification options the recognition will use: the correct interpretation of an example gives E
    * and D_i observations only when it passes the structural checks (configuration within
    * centre_tolerance_factor, the model's rigid-joint angle and joint limits), as the recognition refits nothing
    * else. Default: VerificationOptions' defaults (-tolerance sets centre_tolerance_factor). */
  VerificationOptions verification;
  /** \brief Constraint set: false learns exactly the constraints the input model has (its T_i, the paper's choice
    * per part) plus V for parts without one; true also adds size S and shape H for every part and a distance D to
    * the joint parent where the parent comes earlier in the search order. Default false (-all_constraints). */
  bool all_constraints {false};
  /** \brief With learn_verification, beyond the paper: learn the model's up axis (VerificationParameters::up_axis
    * and max_up_angle). In every verified example whose parts have a support plane (findSupportPlane()), the
    * plane's normal is taken into the refitted central part's frame; the up axis is their mean direction, and the
    * limit the trimmed largest angle of an example's normal to it times 1 + margin (at most 180 degrees). Objects
    * seen in every orientation learn a limit that checks nothing. false writes none and keeps the input's. Default
    * false (-up_axis). See docs/recognition.md#support-plane. */
  bool learn_up_axis {false};
};

/** \brief What was learned for one quantity of one part. */
struct LearnedQuantity
{
  /** \brief The quantity, e.g. "volume", "extended_volume", "size a'_1", "shape e'_2", "distance to torso", "E",
    * "D". */
  std::string what;
  /** \brief Observations used (before trimming). */
  int observations {0};
  /** \brief Far outliers dropped (see LearningOptions::outlier_factor). */
  int outliers {0};
  /** \brief Smallest observed value after dropping the far outliers and trimming (valid when learned). */
  double observed_min {0.0};
  /** \brief Largest observed value after dropping the far outliers and trimming (valid when learned). */
  double observed_max {0.0};
  /** \brief The written interval (for the thresholds E and D: the threshold in max, min = 0). */
  Interval written;
  /** \brief False: too few observations, the input model's value is kept. */
  bool learned {false};
  /** \brief False: neither learned nor in the input model (the constraint is left out). */
  bool constrained {true};
};

/** \brief Learning report for one model part. */
struct PartLearningReport
{
  /** \brief The model part's name. */
  std::string part;
  /** \brief Examples in which a recovered part was assigned to it (its representative). */
  int recovered {0};
  /** \brief Further recovered parts assigned to it (over-segmentation), summed over the examples. */
  int extra {0};
  /** \brief Recovered parts that would have been assigned to it but for LearningOptions::max_centre_offset. */
  int off_centre {0};
  /** \brief What was learned for each of its quantities. */
  std::vector<LearnedQuantity> quantities;
};

/** \brief Learning report for a whole run. */
struct LearningReport
{
  /** \brief Examples learned from. */
  int examples {0};
  /** \brief Per example: the number of model parts recovered. */
  std::vector<int> recovered_per_example;
  /** \brief Per example: the recovered parts joined to the recovered central part through recovered joints (-1
    * when the central part is not recovered; such examples do not count for P_c). */
  std::vector<int> connected_per_example;
  /** \brief Examples whose (structurally consistent part of the) correct interpretation was refitted (gave E / D
    * observations). */
  int verified_examples {0};
  /** \brief Per model part, in the model's part order. */
  std::vector<PartLearningReport> parts;
  /** \brief With LearningOptions::learn_up_axis: the examples that gave an up-axis observation. */
  int up_observations {0};
  /** \brief With LearningOptions::learn_up_axis: the learned up axis, a unit direction in the central part's
    * frame. */
  Eigen::Vector3d up_axis {Eigen::Vector3d::Zero ()};
  /** \brief With LearningOptions::learn_up_axis: the angle quantity ("up angle", degrees). */
  LearnedQuantity up_angle;
  /** \brief P as written. */
  int min_real_matches {0};
  /** \brief Whether P was learned (false: the input's). */
  bool min_real_matches_learned {false};
  /** \brief P_c as written (0 = not checked). */
  int min_connected_matches {0};
};

/** \brief Learns an object model's match constraints (V, V', S, H, D; Sec. 2.5 of Krivic & Solina 2004) and
  * verification parameters (P, E, D_i; Sec. 2.6) from labelled example scans, as the paper set its Table 3 "on
  * the basis of thirty superquadric reconstructions" (docs/learning.md).
  *
  * Rule, per example: every recovered superquadric (planes excluded) with at least \c min_points points and its
  * centre within \c max_centre_offset RMS radii of its points' centroid goes to the model part that holds the most
  * of its points (ties: the lower part index), when that part holds at least \c min_overlap of them. A model
  * part's representative is its assigned part with the most points of it (ties: the lower scene index); the other
  * assigned parts count as over-segmentation. The representatives give the observations, computed with the
  * functions the recognition matches with (part_match_constraints.h): volume, the inertia-ordered sizes and
  * shapes, the extended-volume sum over the matchable scene parts within the input's S_i (observed for V' when the
  * part has neighbours there, else for V, as the matcher applies them), and the distances between representatives'
  * centres for the D_ij constraints. With \c learn_verification the representatives form the interpretation that
  * is verified (InterpretationVerifier with the range points of each recovered part, P, P_c, E and D_i open, the
  * structural checks as the recognition runs them): from the central part (which must be recovered), each
  * representative in search order joins it when the interpretation still passes the structural checks, and the
  * pose-only refit of that interpretation gives the observations: the refit errors of parts without D_i for E, the
  * pole displacements for D_i.
  *
  * Intervals: the observed values, far outliers (\c outlier_factor, on a log scale) and \c trim of each tail
  * dropped, widened by the relative \c margin; thresholds E and D_i: the trimmed maximum times (1 + margin), and
  * the score margin \c score_margin. P: the \c p_quantile of the per-example number of recovered model parts,
  * within [min_real_matches, number of parts]. P_c (\c learn_min_connected): the same quantile, over the examples
  * whose central part is recovered, of the recovered parts joined to it through recovered joints, at most P - 1
  * (0, not checked, when P = 1). A quantity with fewer than \c min_observations observations keeps the input's
  * value; S_i and the rigid-joint angle are kept. Deterministic, and independent of the order of the examples
  * (observations are sorted).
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
