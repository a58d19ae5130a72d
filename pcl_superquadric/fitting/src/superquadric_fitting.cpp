/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/fitting/superquadric_fitting.h>

#include "fitting_detail.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace pcl
{
namespace superquadric
{
using detail::Bounds;
using detail::EmOutcome;
using detail::LmOutcome;
using detail::ViewPriors;
using detail::densityWeights;
using detail::expectationFromDistances;
using detail::levenbergMarquardt;
using detail::radialDistances;
using detail::restartScore;
using detail::robustRefine;
using detail::selectWeighted;
using detail::weightedRms;
using detail::weightedRmsDistance;
using detail::withinBounds;

namespace
{
constexpr Eigen::Index kRobustSubsample = 3000; // robust mode: EM runs on this many points, then polishes on all

/** Deterministic subsample of at most \a count columns (evenly strided). */
Eigen::Matrix3Xd
subsample (const Eigen::Matrix3Xd &points, Eigen::Index count)
{
  if (points.cols () <= count)
    return points;
  Eigen::Matrix3Xd out (3, count);
  const double stride = static_cast<double> (points.cols ()) / static_cast<double> (count);
  for (Eigen::Index i = 0; i < count; ++i)
    out.col (i) = points.col (static_cast<Eigen::Index> (i * stride));
  return out;
}

/** The view priors of a fit on normalised points (ViewPriors), each inactive unless the options ask for it and
  * allow it (a distance cost, the full mode, not robust). */
ViewPriors
viewPriorsFor (const Eigen::Matrix3Xd &normalised, const Eigen::Vector3d &centre, double scale,
               const FitOptions &options, const Eigen::Vector3d &view_point)
{
  ViewPriors priors;
  if (options.robust || options.mode != FitMode::FULL || options.cost == FitCost::SOLINA_BAJCSY)
    return priors;
  if (options.depth_prior_weight > 0.0)
    priors.depth = DepthPrior (normalised, (view_point - centre) / scale, options.depth_prior_ratio,
                               options.depth_prior_weight);
  return priors;
}

Superquadric
normalise (const Superquadric &model, const Eigen::Vector3d &centre, double scale)
{
  Superquadric out = model;
  out.setSize (model.getSize () / scale);
  out.setTranslation ((model.getTranslation () - centre) / scale);
  return out;
}

Superquadric
denormalise (const Superquadric &model, const Eigen::Vector3d &centre, double scale)
{
  Superquadric out = model;
  out.setSize (model.getSize () * scale);
  out.setTranslation (model.getTranslation () * scale + centre);
  return out;
}
} // namespace

/** Empty when the options are usable; otherwise why not. */
static std::string
invalidOptions (const FitOptions &options)
{
  if (!(options.min_epsilon > 0.0) || !(options.max_epsilon >= options.min_epsilon) ||
      !std::isfinite (options.max_epsilon))
    return "invalid fit options: need 0 < min_epsilon <= max_epsilon";
  if (!(options.min_size_fraction > 0.0) || !(options.max_size_factor > options.min_size_fraction) ||
      !std::isfinite (options.max_size_factor))
    return "invalid fit options: need 0 < min_size_fraction < max_size_factor";
  if (!(options.restart_volume_tolerance >= 0.0) || !std::isfinite (options.restart_volume_tolerance))
    return "invalid fit options: need restart_volume_tolerance >= 0";
  if (!(options.depth_prior_weight >= 0.0) || !(options.depth_prior_weight <= kMaxFitDepthPriorWeight) ||
      !(options.depth_prior_ratio > 0.0) || !std::isfinite (options.depth_prior_ratio))
    return "invalid fit options: need depth_prior_weight in [0, 1e6] and depth_prior_ratio > 0";
  return {};
}

/** Empty when the points can support a solid; otherwise why not. */
static std::string
degeneracy (const Eigen::Matrix3Xd &points, int minimum)
{
  if (points.cols () < minimum)
    return "need at least " + std::to_string (minimum) + " points, got " + std::to_string (points.cols ());
  if (!points.allFinite ())
    return "the points contain NaN or Inf";
  const Eigen::Vector3d centre = points.rowwise ().mean ();
  const Eigen::Matrix3Xd centred = points.colwise () - centre;
  const Eigen::Vector3d ev =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> (centred * centred.transpose () / points.cols ()).eigenvalues ();
  if (!(ev[2] > 0.0))
    return "all points coincide";
  const double rel = 1e-10; // relative to the largest spread; far below any sensor noise
  if (ev[1] <= rel * ev[2])
    return "the points are collinear";
  if (ev[0] <= rel * ev[2])
    return "the points are coplanar";
  return {};
}

FitResult
SuperquadricFitter::fit (const Eigen::Matrix3Xd &points) const
{
  return fitRestarting (points, nullptr);
}

FitResult
SuperquadricFitter::fitWithRestarts (const Eigen::Matrix3Xd &points, const Superquadric &initial) const
{
  if (!options_.restarts || !initial.isValid ())
    return fit (points, initial); // the warm start (or its message)
  return fitRestarting (points, &initial);
}

FitResult
SuperquadricFitter::fitRestarting (const Eigen::Matrix3Xd &points, const Superquadric *initial) const
{
  FitResult result;
  result.message = view_point_.allFinite () ? invalidOptions (options_) : "the view point is not finite";
  if (result.message.empty ())
    result.message = degeneracy (points, kMinimumPoints);
  if (!result.message.empty ())
    return result;
  const Eigen::Vector3d centre = points.rowwise ().mean ();
  const double scale = std::sqrt ((points.colwise () - centre).squaredNorm () / points.cols ());
  const Eigen::Matrix3Xd normalised = (points.colwise () - centre) / scale;
  const Bounds bounds {options_.min_size_fraction, options_.max_size_factor, options_.min_epsilon, options_.max_epsilon};

  // Restarts: each principal-axis assignment of the local z axis, a few iterations on a subsample (of the
  // density-filtered points in robust mode).
  Eigen::Matrix3Xd support = normalised;
  std::vector<double> density;
  if (options_.robust)
  {
    density = densityWeights (subsample (normalised, kRobustSubsample));
    support = selectWeighted (subsample (normalised, kRobustSubsample), density);
    if (support.cols () < kMinimumPoints)
      support = normalised;
  }
  // Robust restarts look at more points: with outliers left after the density filter, 256 can mislead.
  const Eigen::Matrix3Xd coarse = subsample (support, options_.robust ? 512 : 256);
  const ViewPriors prior = viewPriorsFor (normalised, centre, scale, options_, view_point_);
  Superquadric best = initialEstimate (support, 2);
  if (options_.restarts)
  {
    std::vector<Superquadric> starts;
    for (int axis = 0; axis < 3; ++axis)
      starts.push_back (initialEstimate (support, axis));
    if (initial)
      starts.push_back (withinBounds (normalise (*initial, centre, scale), options_));
    // The solid behind a surface seen from one side, its axis along the surface's largest spread (an elongated
    // part seen from the side): round, and as deep as the surface's curvature says. (Measured on the figurines'
    // ground-truth regions, the other axis assignments and rounder ends add nothing.)
    if (options_.one_sided_restarts && !options_.robust) // robust mode: outliers mislead the surface's side
      for (const bool from_curvature : {false, true})
      {
        Superquadric start = oneSidedEstimate (support, 2, from_curvature);
        start.setShape (0.5, 1.0);
        starts.push_back (start);
      }
    std::vector<std::pair<double, Superquadric>> outcomes; // (score, model), lower score is better
    for (Superquadric &start : starts)
      start = prior.depth.withinCap (start, options_.min_size_fraction);
    for (const Superquadric &start : starts)
    {
      if (options_.robust)
      {
        // Robust restarts are scored by the mixture likelihood: a superquadric bloated by outliers explains
        // the surface points badly and scores low.
        const EmOutcome em = robustRefine (coarse, std::vector<double> (coarse.cols (), 1.0), start, options_.cost,
                                           FitMode::FULL, bounds, 4, 5, options_.tolerance);
        result.iterations += em.lm.iterations;
        outcomes.emplace_back (-em.log_likelihood, em.lm.model);
      }
      else
      {
        const LmOutcome trial =
            levenbergMarquardt (coarse, nullptr, start, options_.cost, FitMode::FULL, bounds, 15, options_.tolerance,
                                &prior);
        result.iterations += trial.iterations;
        outcomes.emplace_back (restartScore (coarse, trial.model, options_.cost, prior), trial.model);
      }
    }
    double best_score = std::numeric_limits<double>::infinity ();
    for (const auto &outcome : outcomes)
      if (outcome.first < best_score)
      {
        best_score = outcome.first;
        best = outcome.second;
      }
    // Equally good restarts: the smallest solid (the likelihood is not a distance; robust mode keeps the best).
    if (!options_.robust && std::isfinite (best_score))
      for (const auto &outcome : outcomes)
        if (outcome.first <= best_score * (1.0 + options_.restart_volume_tolerance) &&
            outcome.second.volume () < best.volume ())
          best = outcome.second;
  }
  FitResult out = fitFrom (points, denormalise (best, centre, scale), options_.robust ? &density : nullptr);
  out.iterations += result.iterations;
  return out;
}

FitResult
SuperquadricFitter::fit (const Eigen::Matrix3Xd &points, const Superquadric &initial) const
{
  return fitFrom (points, initial, nullptr);
}

FitResult
SuperquadricFitter::fitFrom (const Eigen::Matrix3Xd &points, const Superquadric &initial,
                             const std::vector<double> *density) const
{
  FitResult result;
  result.model = initial;
  const int needed = options_.mode == FitMode::POSE_ONLY ? 6 : kMinimumPoints;
  result.message = view_point_.allFinite () ? invalidOptions (options_) : "the view point is not finite";
  if (result.message.empty ())
    result.message = degeneracy (points, needed);
  if (result.message.empty () && !initial.isValid ())
    result.message = "the initial superquadric is invalid";
  if (!result.message.empty ())
    return result;
  const Eigen::Vector3d centre = points.rowwise ().mean ();
  double scale = std::sqrt ((points.colwise () - centre).squaredNorm () / points.cols ());
  if (!(scale > 0.0) || !std::isfinite (scale))
    return result;
  if (options_.mode == FitMode::POSE_ONLY)
    scale = std::max (scale, initial.getSize ().maxCoeff ()); // keep the fixed size well conditioned
  const Eigen::Matrix3Xd normalised = (points.colwise () - centre) / scale;
  const Bounds fit_bounds {options_.min_size_fraction, options_.max_size_factor, options_.min_epsilon,
                           options_.max_epsilon};

  Superquadric model = normalise (initial, centre, scale);
  if (options_.mode == FitMode::FULL)
    model = withinBounds (model, options_);

  LmOutcome lm;
  std::vector<double> weights;
  std::vector<double> final_distance; // robust mode: radial distances of all points to the final model
  if (options_.robust)
  {
    // EM on a deterministic subsample, then one E-step and a weighted polish on all points.
    const Eigen::Matrix3Xd sample = subsample (normalised, kRobustSubsample);
    EmOutcome em = robustRefine (sample, density ? *density : densityWeights (sample), model, options_.cost,
                                 options_.mode, fit_bounds, options_.robust_rounds, 5, options_.tolerance);
    expectationFromDistances (radialDistances (normalised, em.lm.model), em.sigma, em.inlier_ratio,
                              em.outlier_density, weights);
    lm = levenbergMarquardt (normalised, &weights, em.lm.model, options_.cost, options_.mode, fit_bounds, 10,
                             options_.tolerance);
    lm.iterations += em.lm.iterations;
    final_distance = radialDistances (normalised, lm.model);
    expectationFromDistances (final_distance, em.sigma, em.inlier_ratio, em.outlier_density, weights);
    result.inlier_probability = weights;
  }
  else
  {
    const ViewPriors prior = viewPriorsFor (normalised, centre, scale, options_, view_point_);
    model = prior.depth.withinCap (model, options_.min_size_fraction);
    lm = levenbergMarquardt (normalised, nullptr, model, options_.cost, options_.mode, fit_bounds,
                             options_.max_iterations, options_.tolerance, &prior);
  }
  result.iterations = lm.iterations;

  result.model = denormalise (lm.model, centre, scale);
  result.converged = lm.converged;
  result.success = result.model.isValid ();
  const double unit = options_.cost == FitCost::SOLINA_BAJCSY ? scale * scale * scale : scale * scale;
  result.cost = lm.cost * unit;
  result.rms_distance = (options_.robust ? weightedRms (final_distance, &weights)
                                         : weightedRmsDistance (normalised, nullptr, lm.model)) * scale;
  return result;
}

} // namespace superquadric
} // namespace pcl
