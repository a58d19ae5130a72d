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
  /** \brief Columns (> 0). */
  int width {0};
  /** \brief Rows (> 0). */
  int height {0};
  /** \brief width x height points, row-major (cloud units). */
  std::vector<Eigen::Vector3d> points;
  /** \brief Per point: non-zero when the point was measured (finite). */
  std::vector<std::uint8_t> valid;
  /** \brief Sensor position in the points' frame: a point's depth is (p - sensor_origin) . sensor_axis. The
    * detection and the smoothing of quantised depth use it (depth_quantisation.h), and so do the parts' final fits
    * (PartModelFamily::refine, the superquadric family's depth prior). Default the origin (a cloud in the sensor's
    * frame); must be finite. */
  Eigen::Vector3d sensor_origin {Eigen::Vector3d::Zero ()};
  /** \brief The sensor's viewing direction (optical axis), a unit vector in the points' frame. Default +z; must be
    * finite. */
  Eigen::Vector3d sensor_axis {Eigen::Vector3d::UnitZ ()};
};

/** \brief Parameters of recover-and-select segmentation (docs/segmentation.md#how-it-works). Lengths are in the
  * cloud's units; 0 means "estimate from the data" where noted. recoverAndSelect() refuses values outside the
  * ranges given. */
struct RecoverAndSelectParameters
{
  /** \brief The parameters for a Kinect-class sensor (640 x 480, structured light, depth in metres, quantised in
    * disparity steps): distance_threshold 0.01 m and smooth_radius 3, the rest the defaults (pcl_sq_segment -sensor
    * kinect). At the range of people (2.4-3.8 m) the estimated threshold merges limbs
    * (docs/segmentation.md#thresholds-and-quantised-depth). */
  static RecoverAndSelectParameters
  forKinect ()
  {
    RecoverAndSelectParameters parameters;
    parameters.distance_threshold = 0.01;
    parameters.smooth_radius = 3;
    return parameters;
  }

  /** \brief Distance between seed windows, pixels. Default 10; >= 1 (pcl_sq_segment -seed_spacing). */
  int seed_spacing {10};
  /** \brief Side of a seed window, pixels (all its points must be valid). Default 5; >= 2 (-seed_window). */
  int seed_window {5};
  /** \brief Largest point-to-model distance for a point to join a description (tau), cloud units. 0 (the default):
    * threshold_noise_factor x the image's noise (the median RMS residual of local quadric surfaces fitted to 9 x 9
    * pixel windows), or x the effective noise when the depth is quantised (see depth_step_noise_factor); >= 0
    * (-threshold). */
  double distance_threshold {0.0};
  /** \brief Largest RMS distance of a description's points for it to keep growing, cloud units. 0 (the default):
    * rms_noise_factor x the noise when the threshold is estimated, 0.7 x distance_threshold when it is set; >= 0. */
  double max_rms_error {0.0};
  /** \brief The estimated threshold, in units of the noise. Default 5.0; > 0. */
  double threshold_noise_factor {5.0};
  /** \brief The estimated RMS bar, in units of the noise. Default 2.0; > 0. */
  double rms_noise_factor {2.0};
  /** \brief When the depth is quantised (a Kinect's disparity steps; estimateDepthQuantisation()), the estimated
    * threshold and RMS bar use the effective noise max (noise, depth_step_noise_factor x the depth step at the median
    * depth): a sample rounded to its step is up to half a step off, so the noise is at least half a step (tau = 2.5
    * steps, RMS bar 1 step with the default factors). Default 0.5; >= 0, 0 = off (the local noise alone). */
  double depth_step_noise_factor {0.5};
  /** \brief Edge-preserving smoothing of quantised depth before segmenting (smoothQuantisedDepth()): its window
    * radius in pixels. Applied only where the depth is detected as quantised; the parts are then grown and fitted on
    * the smoothed points (the labels index the same pixels). Meant for Kinect-class clouds whose depth steps at the
    * subjects' range exceed the distance threshold: there a smooth surface comes out as terraces that no threshold
    * keeping parts apart can grow over. Default 0 (off); range [0, 50] (-smooth). */
  int smooth_radius {0};
  /** \brief The smoothing's range sigma, in depth steps at each point's own depth. Default 1.0; > 0
    * (-smooth_sigma). */
  double smooth_range_sigma {1.0};
  /** \brief Seeds on curved surfaces: a seed whose first-family RMS exceeds this fraction of the RMS bar is
    * refitted with every family on its window widened by seed_refit_margin pixels a side, and the most compact
    * description kept (a plane seed on a thin cylinder becomes a superquadric seed). Default 0.5; >= 0, 0 = off. */
  double seed_refit_ratio {0.5};
  /** \brief Pixels added on each side of a seed window for that refit. Default 3; >= 0. */
  int seed_refit_margin {3};
  /** \brief How far (pixels) a description may grow in one stage. Default 0 (seed_spacing); >= 0. */
  int growth_depth {0};
  /** \brief Growing stages between selections (growing and selection interleaved). Default 2; >= 1. */
  int stages_per_selection {2};
  /** \brief Largest number of growing stages. Default 40; >= 1 (-stages). */
  int max_stages {40};
  /** \brief A description has converged (stops growing) when a stage adds fewer than this fraction of its points:
    * it then only picks up stray noise points along its border. Default 0.01; >= 0, 0 = grow while any point is
    * added (-min_growth). */
  double min_growth_fraction {0.01};
  /** \brief A merge trial that failed is tried again only when one of the two descriptions has changed family or
    * its region has grown by more than this fraction since (growth of a few percent does not make a rejected merge
    * acceptable, and re-trying every pair at every selection would dominate the later rounds). Default 0.05; >= 0,
    * 0 = tried again after any change. */
  double merge_retry_growth {0.05};
  /** \brief Re-seeding passes: after growing and selection have ended, new seeds (on a grid of half the spacing)
    * are placed where no selected description explains the points, and growing and selection go on. Default 1;
    * >= 0, 0 = off (-reseed). */
  int reseed_passes {1};
  /** \brief Smallest region kept in the result, points. Default 50; >= 1 (-min_size). */
  int min_region_size {50};
  /** \brief A description tries the other families once its region has this many points. Default 40. */
  int family_switch_points {40};
  /** \brief Fits use at most this many points of a region (a deterministic strided subsample). Default 800;
    * >= 16. */
  int fit_subsample {800};
  /** \brief MDL weight: the benefit of an explained point. Default 1.0; > 0. */
  double point_weight {1.0};
  /** \brief MDL weight: the cost of a point's squared error, in units of tau^2. Default 0.5; >= 0. */
  double error_weight {0.5};
  /** \brief MDL weight: the cost of a model parameter, in points. Default 4.0; >= 0. */
  double parameter_weight {4.0};
  /** \brief After each selection, a selected description with fewer than this fraction of its points not explained
    * by another selected one is dropped (the most redundant first). Default 0.25; range [0, 1], 0 = off. */
  double min_exclusive_fraction {0.25};
};

/** \brief One selected part: its model, the indices (into the organized grid) of the points it explains, and
  * the RMS distance of those points. */
struct RecoveredPart
{
  /** \brief The part's fitted model. */
  std::shared_ptr<const PartModel> model;
  /** \brief Indices into the organized grid of the points it explains. */
  std::vector<int> indices;
  /** \brief RMS distance of those points to the model (cloud units). */
  double rms_distance {0.0};
};

/** \brief Progress report: the stage, the iteration, the number of descriptions alive and of points they
  * explain. */
struct RecoverAndSelectProgress
{
  /** \brief "seeds", "growing", "selection", "reseeding" or "assignment". */
  std::string stage;
  /** \brief The growing stage reached (0 for the seeds). */
  int iteration {0};
  /** \brief Descriptions alive. */
  std::size_t descriptions {0};
  /** \brief Points they explain. */
  std::size_t points_explained {0};
};

/** \brief The outcome: a label per grid point (0 = unassigned, else 1 + index into parts) and the parts. */
struct RecoverAndSelectResult
{
  /** \brief Per grid point: 0 = unassigned, else 1 + the index into parts. */
  std::vector<std::uint32_t> labels;
  /** \brief The selected parts. */
  std::vector<RecoveredPart> parts;
  /** \brief The distance threshold tau used, given or estimated (cloud units). */
  double distance_threshold {0.0};
  /** \brief The RMS bar used, given or estimated (cloud units). */
  double max_rms_error {0.0};
  /** \brief The noise estimate of the image (cloud units). */
  double noise {0.0};
  /** \brief The depth step at the median depth when the depth is quantised, else 0 (cloud units). */
  double depth_step {0.0};
  /** \brief Points moved by the smoothing of quantised depth (0 when it is off or the depth is not quantised). */
  std::size_t smoothed_points {0};
  /** \brief The noise the estimated thresholds used: max (noise, depth_step_noise_factor x depth_step). */
  double effective_noise {0.0};
  /** \brief Growing stages run. */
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
