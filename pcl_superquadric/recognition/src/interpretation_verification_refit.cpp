/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The refits of InterpretationVerifier: pose-only refits of the matched parts to their regions (Eq. 4), E and D_i.
 */
#include "interpretation_verification_detail.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace pcl
{
namespace superquadric
{
using detail::fmt;

namespace
{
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
} // namespace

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

} // namespace superquadric
} // namespace pcl
