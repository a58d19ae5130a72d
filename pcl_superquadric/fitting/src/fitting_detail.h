/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Private to pcl_superquadric_fitting (not installed): what the parts of SuperquadricFitter share, the
 * parameter layout, the per-model constants, the outcomes of the Levenberg-Marquardt and EM loops.
 */
#pragma once

#include <pcl/superquadric/fitting/superquadric_fitting.h>
#include <pcl/superquadric/fitting/depth_prior.h>
#include <pcl/superquadric/common/math_utils.h>

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <vector>

namespace pcl
{
namespace superquadric
{
namespace detail
{
using Vec11 = Eigen::Matrix<double, 11, 1>;
using Mat11 = Eigen::Matrix<double, 11, 11>;

constexpr int kPoseFirst = 5; // index of tx in the parameter layout
constexpr double kNegligibleWeight = 1e-4; // points weighted less are skipped by the least-squares passes

/** \brief Per-model constants of the residual and distance computations, computed once per pass over the
  * points instead of once per point (logs of the sizes, reciprocals of the exponents, the world-to-local
  * transform). */
struct ModelConstants
{
  explicit ModelConstants (const Superquadric &model)
    : rotation (model.getRotation ())
    , world_to_local (model.getRotation ().transpose ())
    , translation (model.getTranslation ())
    , size (model.getSize ())
    , log_size (model.getSize ().array ().log ())
    , e1 (model.getEpsilon1 ())
    , e2 (model.getEpsilon2 ())
    , two_over_e1 (2.0 / e1)
    , two_over_e2 (2.0 / e2)
    , e2_over_e1 (e2 / e1)
    , half_e1 (0.5 * e1)
    , volume_factor (std::sqrt (size.prod ()))
    , min_size (size.minCoeff ())
    , inv_two_size (size.cwiseInverse () * 0.5)
    , dlogf_dsize (-two_over_e2 / size[0], -two_over_e2 / size[1], -two_over_e1 / size[2])
  {}

  /** World point to the local frame. */
  Eigen::Vector3d
  toLocal (const Eigen::Vector3d &world) const
  {
    return world_to_local * (world - translation);
  }

  Eigen::Matrix3d rotation;
  Eigen::Matrix3d world_to_local;
  Eigen::Vector3d translation;
  Eigen::Vector3d size;
  Eigen::Vector3d log_size;
  double e1, e2;
  double two_over_e1, two_over_e2, e2_over_e1, half_e1;
  double volume_factor; // sqrt (a1 a2 a3), the Solina-Bajcsy volume weight
  double min_size;
  Eigen::Vector3d inv_two_size; // 1 / (2 a_k): d sqrt (a1 a2 a3) / d a_k, relative
  Eigen::Vector3d dlogf_dsize; // -2 / (e2 a1), -2 / (e2 a2), -2 / (e1 a3): factors of d log F / d a_k
};

/** \brief r F^(-e1/2) at a local point of norm r with log F = \a log_f: the distance from the centre to the
  * surface along the ray through the point. Computed as r exp(-e1/2 log F) (one exponential), falling back to
  * exp(log r - e1/2 log F) where the factor alone would overflow (points extremely close to the centre). */
inline double
surfaceRadius (double r, double log_f, double half_e1)
{
  const double exponent = -half_e1 * log_f;
  return exponent < 700.0 ? r * std::exp (exponent) : std::exp (std::log (r) + exponent);
}

/** \brief Unsigned radial Euclidean distance |p - c| |1 - F^(-e1/2)| of a world point (as
  * Superquadric::radialDistance, with the per-model constants precomputed). */
inline double
radialDistance (const ModelConstants &c, const Eigen::Vector3d &world)
{
  const Eigen::Vector3d p = c.toLocal (world);
  const double r = p.norm ();
  if (r == 0.0)
    return c.min_size;
  const double lx = safeLogAbs (p.x ()) - c.log_size[0];
  const double ly = safeLogAbs (p.y ()) - c.log_size[1];
  const double lz = safeLogAbs (p.z ()) - c.log_size[2];
  const double log_s = logSumExp (c.two_over_e2 * lx, c.two_over_e2 * ly);
  const double log_f = logSumExp (c.e2_over_e1 * log_s, c.two_over_e1 * lz);
  return std::abs (r - surfaceRadius (r, log_f, c.half_e1));
}

/** Everything the Levenberg-Marquardt loop needs about one parameter set. */
struct Evaluation
{
  double cost {0.0};
  Mat11 jtj {Mat11::Zero ()};
  Vec11 jtr {Vec11::Zero ()};
};

/** What a fit seen from one side adds to the distances of its points (on the normalised points): the depth prior,
  * inactive unless the options ask for it. */
struct ViewPriors
{
  DepthPrior depth;

  bool
  active () const
  {
    return depth.active ();
  }
};

struct Bounds
{
  double min_size;
  double max_size;
  double min_epsilon;
  double max_epsilon;
};

struct LmOutcome
{
  Superquadric model;
  double cost {0.0};
  int iterations {0};
  bool converged {false};
};

/** Outcome of the robust expectation-maximisation. */
struct EmOutcome
{
  LmOutcome lm;
  std::vector<double> weights;
  double log_likelihood {-std::numeric_limits<double>::infinity ()};
  double sigma {0.0};
  double inlier_ratio {0.5};
  double outlier_density {1.0};
};

// fitting_costs.cpp: the cost of a parameter set and its normal equations; distances of points to a model.
Evaluation
evaluate (const Eigen::Matrix3Xd &points, const std::vector<double> *weights, const Superquadric &model,
          FitCost cost, bool with_jacobian, const ViewPriors *prior);

double
weightedRms (const std::vector<double> &distance, const std::vector<double> *weights);

std::vector<double>
radialDistances (const Eigen::Matrix3Xd &points, const Superquadric &model);

double
weightedRmsDistance (const Eigen::Matrix3Xd &points, const std::vector<double> *weights, const Superquadric &model);

// levenberg_marquardt.cpp
LmOutcome
levenbergMarquardt (const Eigen::Matrix3Xd &points, const std::vector<double> *weights, Superquadric model,
                    FitCost cost, FitMode mode, const Bounds &bounds, int max_iterations, double tolerance,
                    const ViewPriors *prior = nullptr);

// robust_fitting.cpp: the robust mode (density filter, EM over a mixture of the radial distances).
std::vector<double>
densityWeights (const Eigen::Matrix3Xd &points);

Eigen::Matrix3Xd
selectWeighted (const Eigen::Matrix3Xd &points, const std::vector<double> &weights);

double
expectationFromDistances (const std::vector<double> &distance, double sigma, double inlier_ratio,
                          double outlier_density, std::vector<double> &weights, bool with_likelihood = true);

EmOutcome
robustRefine (const Eigen::Matrix3Xd &points, std::vector<double> weights, const Superquadric &initial,
              FitCost cost, FitMode mode, const Bounds &bounds, int rounds, int lm_iterations, double tolerance);

// initial_estimates.cpp: starting points and the scoring of restarts (besides SuperquadricFitter::initialEstimate
// and oneSidedEstimate).
double
restartScore (const Eigen::Matrix3Xd &points, const Superquadric &model, FitCost cost, const ViewPriors &prior);

Superquadric
withinBounds (Superquadric model, const FitOptions &options);

} // namespace detail
} // namespace superquadric
} // namespace pcl
