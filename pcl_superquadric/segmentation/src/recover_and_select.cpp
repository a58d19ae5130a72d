/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/segmentation/recover_and_select.h>
#include <pcl/superquadric/segmentation/depth_quantisation.h>

#include "recover_and_select_detail.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace pcl
{
namespace superquadric
{
using detail::Claims;
using detail::Description;
using detail::MergeMemory;
using detail::Scratch;
using detail::dropRedundant;
using detail::gather;
using detail::growDescription;
using detail::maxThreads;
using detail::mergeAdjacent;
using detail::neighbourSpacing;
using detail::placeSeeds;
using detail::refitWeakSeeds;
using detail::seedResidual;
using detail::selectDescriptions;
using detail::windowNoise;

bool
recoverAndSelect (const OrganizedPoints &input, const std::vector<std::shared_ptr<const PartModelFamily>> &families,
                  const RecoverAndSelectParameters &p, RecoverAndSelectResult &result, std::string &error,
                  const std::function<void (const RecoverAndSelectProgress &)> &progress)
{
  result = RecoverAndSelectResult ();
  const std::size_t n = static_cast<std::size_t> (input.width) * static_cast<std::size_t> (input.height);
  if (input.width <= 0 || input.height <= 0 || input.points.size () != n || input.valid.size () != n)
  {
    error = "the range image is empty or its size does not match width x height";
    return false;
  }
  if (!input.sensor_origin.allFinite () || !input.sensor_axis.allFinite ())
  {
    error = "the sensor pose (origin or axis) is not finite";
    return false;
  }
  if (families.empty () || std::any_of (families.begin (), families.end (), [] (const auto &f) { return !f; }))
  {
    error = "no part model family given";
    return false;
  }
  if (p.seed_spacing < 1 || p.seed_window < 2 || p.stages_per_selection < 1 || p.max_stages < 1 ||
      p.min_region_size < 1 || p.fit_subsample < 16 || !(p.min_growth_fraction >= 0.0) || !(p.threshold_noise_factor > 0.0) ||
      !(p.rms_noise_factor > 0.0) || !(p.seed_refit_ratio >= 0.0) || p.seed_refit_margin < 0 || !(p.distance_threshold >= 0.0) ||
      !(p.max_rms_error >= 0.0) || p.growth_depth < 0 || !(p.point_weight > 0.0) || !(p.error_weight >= 0.0) ||
      !(p.min_exclusive_fraction >= 0.0 && p.min_exclusive_fraction <= 1.0) ||
      !(p.parameter_weight >= 0.0) || p.reseed_passes < 0 || !(p.merge_retry_growth >= 0.0) || !std::isfinite (p.merge_retry_growth))
  {
    error = "invalid segmentation parameters (non-positive window, spacing, stage counts or weights)";
    return false;
  }
  if (!(p.depth_step_noise_factor >= 0.0) || !std::isfinite (p.depth_step_noise_factor))
  {
    error = "invalid segmentation parameters (depth_step_noise_factor must be a non-negative number)";
    return false;
  }
  if (p.smooth_radius < 0 || p.smooth_radius > 50 || !(p.smooth_range_sigma > 0.0) || !std::isfinite (p.smooth_range_sigma))
  {
    error = "invalid segmentation parameters (smooth_radius must be in [0, 50] pixels, smooth_range_sigma a positive "
            "number of depth steps)";
    return false;
  }
  std::size_t valid_count = 0;
  for (std::size_t i = 0; i < n; ++i)
    valid_count += input.valid[i] != 0;
  result.labels.assign (n, 0);
  if (valid_count == 0)
  {
    error = "the range image has no valid (finite) point";
    return false;
  }

  // Quantised depth (a Kinect's disparity steps) is detected on the input; the optional smoothing removes the steps.
  const double max_step = 4.0 * std::max (neighbourSpacing (input), 1e-12); // larger 3-D steps between neighbours are depth jumps
  const DepthQuantisation quantisation = estimateDepthQuantisation (input, max_step);
  result.depth_step = quantisation.step;
  OrganizedPoints smoothed;
  if (p.smooth_radius > 0 && quantisation.quantised)
  {
    smoothed = input;
    result.smoothed_points = smoothQuantisedDepth (smoothed, quantisation.coefficient, p.smooth_radius, p.smooth_range_sigma);
  }
  const OrganizedPoints &grid = result.smoothed_points > 0 ? smoothed : input;
  std::vector<Description> descs = placeSeeds (grid, *families[0], p.seed_window, p.seed_spacing, 0, nullptr);
  if (descs.empty ())
  {
    error = "no seed window of " + std::to_string (p.seed_window) + "x" + std::to_string (p.seed_window) +
            " valid points could be fitted";
    return false;
  }
  const std::vector<double> window_noise = windowNoise (grid, 4, 8, max_step);
  const double sigma = window_noise.empty () ? seedResidual (descs) : window_noise[window_noise.size () / 2];
  result.noise = sigma;
  // With quantised depth the local noise is below the step (and the smoothing lowers it further): the noise is at
  // least a fraction of the step.
  double effective_sigma = sigma;
  if (p.distance_threshold <= 0.0 && p.depth_step_noise_factor > 0.0)
    effective_sigma = std::max (sigma, p.depth_step_noise_factor * result.depth_step);
  result.effective_noise = effective_sigma;
  double tau = p.distance_threshold, max_rms = p.max_rms_error;
  if (tau <= 0.0)
  {
    tau = p.threshold_noise_factor * effective_sigma;
    if (max_rms <= 0.0)
      max_rms = p.rms_noise_factor * effective_sigma;
  }
  if (max_rms <= 0.0)
    max_rms = 0.7 * tau;
  result.distance_threshold = tau;
  result.max_rms_error = max_rms;
  if (!(tau > 0.0) || !std::isfinite (tau))
  {
    error = "cannot estimate a distance threshold (all points coincide?); set it explicitly";
    return false;
  }
  refitWeakSeeds (descs, grid, families, tau, max_rms, max_step, p);
  auto report = [&] (const char *stage, int iteration) {
    if (!progress)
      return;
    RecoverAndSelectProgress r;
    r.stage = stage;
    r.iteration = iteration;
    r.descriptions = descs.size ();
    std::vector<std::uint8_t> seen (n, 0);
    for (const Description &d : descs)
      for (int idx : d.region)
        if (!seen[idx])
        {
          seen[idx] = 1;
          ++r.points_explained;
        }
    progress (r);
  };
  report ("seeds", 0);

  const int depth = p.growth_depth > 0 ? p.growth_depth : p.seed_spacing;
  int stage = 0;
  bool selected_once = false;
  MergeMemory merge_memory;
  for (Description &d : descs)
    d.id = merge_memory.next_id++;
  Claims claims;
  // Growing and selection, interleaved until nothing grows (or the stage budget is spent).
  auto growAndSelect = [&] () {
    while (stage < p.max_stages)
    {
      bool any_growing = false;
      for (int k = 0; k < p.stages_per_selection && stage < p.max_stages; ++k, ++stage)
      {
        std::vector<Scratch> scratch (static_cast<std::size_t> (maxThreads ()));
        if (selected_once)
          claims.compute (descs, n);
#pragma omp parallel for schedule(dynamic, 4)
        for (std::size_t i = 0; i < descs.size (); ++i)
        {
          int t = 0;
#ifdef _OPENMP
          t = omp_get_thread_num ();
#endif
          growDescription (descs[i], grid, families, tau, max_rms, max_step, depth, selected_once, p, scratch[t],
                           selected_once ? &claims : nullptr, static_cast<int> (i));
        }
        any_growing = std::any_of (descs.begin (), descs.end (), [] (const Description &d) { return d.growing; });
        report ("growing", stage + 1);
        if (!any_growing)
          break;
      }
      const std::vector<std::size_t> keep = selectDescriptions (descs, n, tau, p);
      std::vector<Description> survivors;
      survivors.reserve (keep.size ());
      for (std::size_t i : keep)
        survivors.push_back (std::move (descs[i]));
      descs.swap (survivors);
      if (mergeAdjacent (descs, grid, families, tau, max_rms, p, merge_memory) > 0)
        any_growing = true;
      dropRedundant (descs, n, p);
      selected_once = true;
      report ("selection", stage);
      if (!any_growing)
        break;
    }
  };
  growAndSelect ();
  // Re-seeding: where a part's first description covered only some of it (a model fitted to one side of a torso
  // does not reach its other side within tau) and the seeds there lost the selection, nothing explains the rest.
  // New seeds on what is left unexplained (a denser grid) grow, compete and merge like the first ones.
  for (int pass = 0; pass < p.reseed_passes && stage < p.max_stages; ++pass)
  {
    std::vector<std::uint8_t> explained (n, 0);
    for (const Description &d : descs)
      for (int idx : d.region)
        explained[idx] = 1;
    const int spacing = std::max (1, p.seed_spacing / 2);
    std::vector<Description> fresh = placeSeeds (grid, *families[0], p.seed_window, spacing, spacing / 2, &explained);
    refitWeakSeeds (fresh, grid, families, tau, max_rms, max_step, p);
    if (fresh.empty ())
      break;
    for (Description &d : fresh)
    {
      d.id = merge_memory.next_id++;
      descs.push_back (std::move (d));
    }
    report ("reseeding", stage);
    growAndSelect ();
  }
  result.stages = stage;

  // Every point goes to the selected model that explains it best (within tau), or to none.
  claims.compute (descs, n);
  const std::vector<float> &best = claims.best_sqr_distance;
  const std::vector<int> &owner = claims.owner;
  std::vector<std::vector<int>> members (descs.size ());
  for (std::size_t idx = 0; idx < n; ++idx)
    if (owner[idx] >= 0)
      members[owner[idx]].push_back (static_cast<int> (idx));
  for (std::size_t i = 0; i < descs.size (); ++i)
  {
    if (static_cast<int> (members[i].size ()) < p.min_region_size)
      continue;
    RecoveredPart part;
    part.model = descs[i].model;
    part.indices = members[i];
    // Final fit on the points the part was given (its description's region may have reached further along
    // surfaces it does not own, e.g. a strip of the table next to a wall, and its warm-started fits may have kept
    // a shape from its seed). PartModelFamily::refine starts from the part's model, so by the family's own
    // measure it is about as good or better; the segmenter's distance can disagree (the radial distance of a superquadric
    // overstates it near the ends of an elongated part), so it does not judge.
    // The fit knows where the sensor was (the superquadric family's depth prior).
    double s = 0.0;
    if (std::shared_ptr<const PartModel> refitted =
            families[descs[i].family]->refine (gather (grid, members[i], p.fit_subsample), *descs[i].model,
                                                 grid.sensor_origin))
    {
      part.model = refitted;
      for (int idx : members[i])
      {
        const double d = refitted->distance (grid.points[idx]);
        s += d * d;
      }
    }
    else
      for (int idx : members[i])
        s += best[idx];
    part.rms_distance = std::sqrt (s / members[i].size ());
    const auto label = static_cast<std::uint32_t> (result.parts.size () + 1);
    for (int idx : members[i])
      result.labels[idx] = label;
    result.parts.push_back (std::move (part));
  }
  report ("assignment", stage);
  return true;
}

} // namespace superquadric
} // namespace pcl
