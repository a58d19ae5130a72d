/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/segmentation/part_model.h>

#include <Eigen/Core>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief An organized grid of points (a range image): width x height, row-major, with validity. */
struct OrganizedPoints
{
  int width {0};
  int height {0};
  std::vector<Eigen::Vector3d> points;
  std::vector<std::uint8_t> valid;
  /** Sensor position and viewing direction (optical axis) in the points' frame: a point's depth is
    * (p - sensor_origin) . sensor_axis. The detection and the smoothing of quantised depth use them (see
    * depth_quantisation.h), and the parts' final fits the sensor position (PartModelFamily::refine, the
    * superquadric family's depth prior); the defaults are a cloud in the sensor's frame (origin 0, looking along
    * +z). Both must be finite. */
  Eigen::Vector3d sensor_origin {Eigen::Vector3d::Zero ()};
  Eigen::Vector3d sensor_axis {Eigen::Vector3d::UnitZ ()};
};

/** \brief Parameters of recover-and-select segmentation. Lengths are in the cloud's units; 0 means "estimate from
  * the data" where noted. */
struct RecoverAndSelectParameters
{
  /** \brief The parameters for a Kinect-class sensor (640 x 480, structured light, depth in metres, quantised in
    * disparity steps): distance_threshold 0.01 m and smooth_radius 3, the rest the defaults. Measured with these:
    * the real mOSD scans 13 of 14 objects, the simulated tabletop set 43 of 43 and the people sets (2.4-3.8 m away)
    * 18 of 19 people end to end; the estimated threshold merges people's limbs at that range (README, Kinect-scale
    * data). pcl_sq_segment -sensor kinect. */
  static RecoverAndSelectParameters
  forKinect ()
  {
    RecoverAndSelectParameters parameters;
    parameters.distance_threshold = 0.01;
    parameters.smooth_radius = 3;
    return parameters;
  }

  /** Distance between seed windows, pixels. */
  int seed_spacing {10};
  /** Side of a seed window, pixels (all its points must be valid). */
  int seed_window {5};
  /** Largest point-to-model distance for a point to join a description (tau). 0: threshold_noise_factor x the
    * image's noise (the median RMS residual of local quadric surfaces fitted to 9 x 9 pixel windows), or of the
    * effective noise when the depth is quantised (see depth_step_noise_factor). */
  double distance_threshold {0.0};
  /** Largest RMS distance of a description's points for it to keep growing. 0: rms_noise_factor x the noise when
    * the threshold is estimated, 0.7 x distance_threshold when it is set. */
  double max_rms_error {0.0};
  /** The estimated threshold in units of the noise. */
  double threshold_noise_factor {5.0};
  /** The estimated RMS bar in units of the noise. */
  double rms_noise_factor {2.0};
  /** When the depth is quantised (a Kinect's disparity steps; estimateDepthQuantisation), the estimated threshold
    * and RMS bar use the effective noise max(noise, depth_step_noise_factor x the depth step at the median depth):
    * a sample rounded to its step is up to half a step off, so the noise is at least half a step (tau = 2.5
    * steps, RMS bar 1 step with the default factors). 0: off (the local noise alone). */
  double depth_step_noise_factor {0.5};
  /** Edge-preserving smoothing of quantised depth before segmenting (smoothQuantisedDepth in depth_quantisation.h):
    * its window radius in pixels, 0 = off. Applied only where the depth is detected as quantised; the parts are
    * then grown and fitted on the smoothed points (the labels index the same pixels). For Kinect-class clouds whose
    * depth steps at the subjects' range exceed the distance threshold (about 3.5 cm at 3.5 m against 1 cm): there
    * a smooth surface comes out as terraces that no threshold keeping parts apart can grow over. */
  int smooth_radius {0};
  /** The smoothing's range sigma, in depth steps at each point's own depth (> 0). */
  double smooth_range_sigma {1.0};
  /** Seeds on curved surfaces: a seed whose first-family RMS exceeds this fraction of the RMS bar is refitted with
    * every family on its window widened by seed_refit_margin pixels a side, and the most compact description
    * kept (a plane seed on a thin cylinder becomes a superquadric seed). 0: off. */
  double seed_refit_ratio {0.5};
  /** Pixels added on each side of a seed window for that refit. */
  int seed_refit_margin {3};
  /** How far (pixels) a description may grow in one stage. 0: seed_spacing. */
  int growth_depth {0};
  /** Growing stages between selections (growing and selection interleaved). */
  int stages_per_selection {2};
  /** Largest number of growing stages. */
  int max_stages {40};
  /** A description has converged (stops growing) when a stage adds fewer than this fraction of its points: it then
    * only picks up stray noise points along its border. 0: grow while any point is added. */
  double min_growth_fraction {0.01};
  /** A merge trial that failed is tried again only when one of the two descriptions has changed family or its
    * region has grown by more than this fraction since (growth of a few percent does not make a rejected merge
    * acceptable, and re-trying every pair at every selection is most of the time of the later rounds). 0: tried
    * again after any change. */
  double merge_retry_growth {0.05};
  /** Re-seeding passes: after growing and selection have ended, new seeds (on a grid of half the spacing) are
    * placed where no selected description explains the points, and growing and selection go on. 0: off. */
  int reseed_passes {1};
  /** Smallest region kept in the result. */
  int min_region_size {50};
  /** A description tries the other families once its region has this many points. */
  int family_switch_points {40};
  /** Fits use at most this many points of a region (a deterministic strided subsample). */
  int fit_subsample {800};
  /** MDL weights: benefit of an explained point, cost of its squared error (in units of tau^2), cost of a
    * parameter (in points). */
  double point_weight {1.0};
  double error_weight {0.5};
  double parameter_weight {4.0};
  /** After each selection, a selected description with fewer than this fraction of its points not explained by
    * another selected one is dropped (the most redundant first). 0: off. */
  double min_exclusive_fraction {0.25};
};

/** \brief One selected part: its model, the indices (into the organized grid) of the points it explains, and
  * the RMS distance of those points. */
struct RecoveredPart
{
  std::shared_ptr<const PartModel> model;
  std::vector<int> indices;
  double rms_distance {0.0};
};

/** \brief Progress report: the stage ("seeds", "growing", "selection", "assignment"), the iteration, the number of
  * descriptions alive and of points they explain. */
struct RecoverAndSelectProgress
{
  std::string stage;
  int iteration {0};
  std::size_t descriptions {0};
  std::size_t points_explained {0};
};

/** \brief The outcome: a label per grid point (0 = unassigned, else 1 + index into parts) and the parts. */
struct RecoverAndSelectResult
{
  std::vector<std::uint32_t> labels;
  std::vector<RecoveredPart> parts;
  double distance_threshold {0.0};
  double max_rms_error {0.0};
  /** The noise estimate of the image (cloud units). */
  double noise {0.0};
  /** The depth step at the median depth when the depth is quantised, else 0 (cloud units). */
  double depth_step {0.0};
  /** Points moved by the smoothing of quantised depth (0 when it is off or the depth is not quantised). */
  std::size_t smoothed_points {0};
  /** The noise the estimated thresholds used: max(noise, depth_step_noise_factor x depth_step). */
  double effective_noise {0.0};
  int stages {0};
};

/** \brief Recover-and-select segmentation of an organized range image into part models (Leonardis, Jaklic &
  * Solina 1997; Section 2.3 of Krivic & Solina 2004): seeds everywhere, growing (compatible neighbouring points
  * join, the model is refitted), and selection by minimum description length, interleaved until nothing grows;
  * then every point goes to the selected model that explains it best, or to none. Descriptions start as the
  * first family (planes by default) and switch to another family (superquadrics) when that describes the region
  * more compactly. After the first selection, descriptions compete for points: one grows only into points it
  * explains at least as well as the description that explains them best, unless that one is of a poorer family
  * and at most twice its size (a face of its box); and it stops when a stage adds under min_growth_fraction of its
  * points. Seeds, growing and the merge trials run in parallel (OpenMP); the result does not depend on the
  * thread count.
  * \param[in] grid the range image
  * \param[in] families the part model families, the seeds' family first
  * \param[in] parameters the parameters
  * \param[out] result labels and parts
  * \param[out] error the reason on failure
  * \param[in] progress optional progress callback (called from the calling thread)
  */
bool
recoverAndSelect (const OrganizedPoints &grid, const std::vector<std::shared_ptr<const PartModelFamily>> &families,
                  const RecoverAndSelectParameters &parameters, RecoverAndSelectResult &result, std::string &error,
                  const std::function<void (const RecoverAndSelectProgress &)> &progress = {});

} // namespace superquadric
} // namespace pcl
