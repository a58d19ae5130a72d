/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/common/superquadric.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief The error measure minimised by the fitter. */
enum class FitCost
{
  /** \brief Solina-Bajcsy: G = a1 a2 a3 sum (F^e1 - 1)^2 (Eq. 4 of Krivic & Solina 2004). */
  SOLINA_BAJCSY,
  /** \brief Sum of squared radial Euclidean distances |p - c| (1 - F^(-e1/2)): closer to the Euclidean distance than
    * Eq. 4 under heavy noise, but it overstates the distance where the surface is oblique to the ray from the centre
    * (near the ends of elongated parts). */
  RADIAL_DISTANCE,
  /** \brief Sum of squared approximate Euclidean distances (Superquadric::signedApproximateDistance: the distance to
    * the surface point below the point's foot on the tangent plane where the ray from the centre meets the surface).
    * Unlike the two above it weights every point alike whatever its place on an elongated part, so a surface seen from
    * one side is not stretched along the line of sight. */
  APPROXIMATE_DISTANCE
};

/** \brief Which parameters the fitter may change. */
enum class FitMode
{
  /** \brief All 11 parameters: size, shape and pose. */
  FULL,
  /** \brief Translation and rotation only; size and shape stay those of the initial superquadric (the paper's
    * verification refit, Eq. 4 with Lambda = pose). */
  POSE_ONLY
};

/** \brief The largest FitOptions::depth_prior_weight accepted (larger weights overflow the cost of a solid far
  * deeper than the cap). */
constexpr double kMaxFitDepthPriorWeight = 1e6;

/** \brief Options of SuperquadricFitter. Defaults suit clouds of any scale (the fitter normalises internally); a
  * fit with invalid options fails with a message (FitResult::message). */
struct FitOptions
{
  /** \brief Error measure. Default SOLINA_BAJCSY (the paper's Eq. 4). */
  FitCost cost {FitCost::SOLINA_BAJCSY};
  /** \brief Parameters allowed to change. Default FULL. */
  FitMode mode {FitMode::FULL};
  /** \brief Lower bound of e1 and e2. Default 0.1; > 0. */
  double min_epsilon {0.1};
  /** \brief Upper bound of e1 and e2. Default 1.9; >= min_epsilon. */
  double max_epsilon {1.9};
  /** \brief Smallest semi-axis, as a fraction of the cloud's RMS radius about its centroid. Default 1e-3; > 0. */
  double min_size_fraction {1e-3};
  /** \brief Largest semi-axis, as a multiple of the cloud's RMS radius about its centroid. A surface seen from one
    * side (half a limb, the end of a box) is also fitted well by a far larger superquadric whose flank passes
    * through it; the bound keeps the fit about the size of its points (a solid's semi-axes are at most about 1.8
    * times the RMS radius of any large patch of its surface). Default 3.0; > min_size_fraction
    * (pcl_sq_fit -max_size). See docs/segmentation.md#fitting-a-part-seen-from-one-side. */
  double max_size_factor {3.0};
  /** \brief Largest number of Levenberg-Marquardt iterations of the final refinement. Default 100; >= 1. */
  int max_iterations {100};
  /** \brief Relative decrease of the cost below which the iteration has converged. Default 1e-6; > 0. */
  double tolerance {1e-6};
  /** \brief Try the three principal-axis assignments of the local z axis (ignored with a warm start). Default
    * true. */
  bool restarts {true};
  /** \brief With restarts: also start from the solids a surface seen from one side suggests (oneSidedEstimate(),
    * local z along the largest spread, e1 = 0.5, e2 = 1; depth from a round cross-section and from the curvature).
    * From the points' own box alone, a half limb often converges to a superquadric two to three times its volume
    * that passes through the same points. Not in robust mode. Default false (the paper's fitter); the segmenter's
    * superquadric family turns it on (docs/segmentation.md#fitting-a-part-seen-from-one-side). */
  bool one_sided_restarts {false};
  /** \brief With restarts: among the restarts whose RMS distance is within this fraction of the best one's, the
    * one of the smallest volume is refined (the surface seen does not tell the depth of the solid behind it; the
    * smallest solid that explains it as well is the one the data support). Default 0 (the best RMS wins; the
    * segmenter's superquadric family uses 0.03); >= 0. */
  double restart_volume_tolerance {0.0};
  /** \brief Weight of the prior on the depth of a surface seen from one side (DepthPrior): with a distance cost in
    * the full mode, a solid deeper along the line of sight from the fitter's view point
    * (SuperquadricFitter::setViewPoint) than the points' extents suggest pays this times the number of points
    * times the excess squared (the squared distances' units). Not in robust mode, nor with the Solina-Bajcsy cost
    * (its residuals are not distances). Default 0 (off); range [0, kMaxFitDepthPriorWeight]. See
    * docs/segmentation.md#fitting-a-part-seen-from-one-side. */
  double depth_prior_weight {0.0};
  /** \brief The depth prior's cap across the line of sight, as a multiple of the points' smaller half extent there
    * (DepthPrior's ratio). Default 1.25; > 0. */
  double depth_prior_ratio {1.25};
  /** \brief Outlier-robust mode: expectation-maximisation over a Gaussian-inlier / uniform-outlier mixture of the
    * radial distances, with annealed inlier scale, alternating with weighted Levenberg-Marquardt. Default false
    * (pcl_sq_fit -robust). */
  bool robust {false};
  /** \brief Robust mode: largest number of expectation-maximisation rounds (it stops when the inlier scale
    * settles). Default 12; >= 1. */
  int robust_rounds {12};
};

/** \brief Outcome of a fit. */
struct FitResult
{
  /** \brief The fitted superquadric (world coordinates). */
  Superquadric model;
  /** \brief Root-mean-square radial Euclidean distance of the (inlier-weighted) points to the fitted surface. */
  double rms_distance {0.0};
  /** \brief Final value of the minimised cost (Eq. 4 or the sum of squared distances, plus the depth prior's term where
    * it is on), in the cloud's units. */
  double cost {0.0};
  /** \brief Levenberg-Marquardt iterations used, over all restarts and rounds. */
  int iterations {0};
  /** \brief True when the final refinement met the tolerance before max_iterations. */
  bool converged {false};
  /** \brief False when the input could not be fitted (too few or degenerate points); model is then the input guess. */
  bool success {false};
  /** \brief Why the fit failed, when success is false. */
  std::string message;
  /** \brief Robust mode: the posterior inlier probability of each point (empty otherwise). */
  std::vector<double> inlier_probability;
};

/** \brief Recovers a superquadric from 3-D points with Levenberg-Marquardt and analytic derivatives
  * (Solina & Bajcsy 1990), with principal-axis restarts, bounds on the exponents, warm start, a pose-only
  * mode and an outlier-robust mode.
  *
  * The fitter is stateless apart from its options: fit() is const and may be called from several threads.
  */
class SuperquadricFitter
{
public:
  /** \brief Fitter with default options. */
  SuperquadricFitter () = default;
  /** \brief Fitter with the given options. */
  explicit SuperquadricFitter (const FitOptions &options) : options_ (options) {}

  /** \brief Set the options. */
  void setOptions (const FitOptions &options) { options_ = options; }
  /** \brief Get the options. */
  const FitOptions &getOptions () const { return options_; }

  /** \brief Set where the points were seen from: the sensor's position in the points' frame (the origin by
    * default, PCL's default sensor origin). What the depth prior (FitOptions::depth_prior_weight) measures depth
    * along; a property of the scan, not of the fit, hence not in FitOptions. A non-finite point makes fits fail
    * with a message. */
  void setViewPoint (const Eigen::Vector3d &view_point) { view_point_ = view_point; }
  /** \brief Get the view point. */
  const Eigen::Vector3d &getViewPoint () const { return view_point_; }

  /** \brief Fit from scratch (initial estimate from centroid and scatter matrix).
    * \param[in] points 3xN finite points; at least 11 for a full fit
    */
  FitResult
  fit (const Eigen::Matrix3Xd &points) const;

  /** \brief Fit starting from a given superquadric (warm start; no restarts).
    * \param[in] points 3xN finite points
    * \param[in] initial the starting superquadric; in POSE_ONLY mode its size and shape are kept
    */
  FitResult
  fit (const Eigen::Matrix3Xd &points, const Superquadric &initial) const;

  /** \brief Fit with the restarts of fit(points), \a initial among the starts (with restarts off: the same as
    * fit(points, initial)). A superquadric grown from a small seed by warm starts can keep a shape that
    * the whole region no longer supports (a half limb twice as deep as wide); this lets a fresh start compete.
    * \param[in] points 3xN finite points; at least 11
    * \param[in] initial one more start (a previous fit of these or similar points)
    */
  FitResult
  fitWithRestarts (const Eigen::Matrix3Xd &points, const Superquadric &initial) const;

  /** \brief Initial estimate from centroid and scatter matrix, local z along principal axis \a z_axis
    * (0 = smallest spread, 2 = largest).
    */
  static Superquadric
  initialEstimate (const Eigen::Matrix3Xd &points, int z_axis);

  /** \brief Initial estimate for a surface seen from one side: as initialEstimate(), but with the semi-axis along
    * the points' smallest spread (the line of sight) given a depth and the centre moved that far behind the
    * surface, to the side it curves away to (from a quadratic height field over the points).
    * \param[in] points 3xN points
    * \param[in] z_axis principal axis of the local z axis (0 = smallest spread, 2 = largest)
    * \param[in] depth_from_curvature false: the depth is the half extent along the middle principal axis (a
    *            round cross-section); true: the radius of curvature across that axis (clamped to the extents)
    * \return the estimate, with e1 = e2 = 1; initialEstimate()'s when the points are flat
    */
  static Superquadric
  oneSidedEstimate (const Eigen::Matrix3Xd &points, int z_axis, bool depth_from_curvature);

  /** \brief Minimum number of points for a full fit. */
  static constexpr int kMinimumPoints = Superquadric::kParameterCount;

private:
  /** \brief fit(points) and fitWithRestarts(): the restarts, \a initial (when given) among them, then the refinement.
    */
  FitResult
  fitRestarting (const Eigen::Matrix3Xd &points, const Superquadric *initial) const;

  /** \brief Warm-start fit; \a density, when given, are the robust mode's initial weights (already computed). */
  FitResult
  fitFrom (const Eigen::Matrix3Xd &points, const Superquadric &initial, const std::vector<double> *density) const;

  FitOptions options_;
  Eigen::Vector3d view_point_ {Eigen::Vector3d::Zero ()};
};

/** \brief Cost and gradient of a single point, exposed for tests of the analytic derivatives.
  *
  * The gradient is with respect to [a1 a2 a3 e1 e2 tx ty tz wx wy wz], where w is a rotation vector applied in
  * the local frame: R = R0 * exp([w]x), evaluated at w = 0.
  * \param[in] point world point
  * \param[in] model the superquadric (R0 is its rotation)
  * \param[in] cost which residual
  * \param[out] gradient d residual / d parameters
  * \return the residual
  */
double
pointResidual (const Eigen::Vector3d &point, const Superquadric &model, FitCost cost,
               Eigen::Matrix<double, 11, 1> &gradient);

} // namespace superquadric
} // namespace pcl
