/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/segmentation/part_model_families.h>
#include <pcl/superquadric/segmentation/recover_and_select.h>
#include <pcl/superquadric/common/superquadric_part.h>

#include <pcl/PointIndices.h>
#include <pcl/point_types.h>
#include <pcl/pcl_base.h>

#include <functional>
#include <memory>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief Recover-and-select segmentation of an organized cloud (a range image) into superquadric parts and
  * planes, PCL style: setInputCloud () with an organized cloud (optionally setIndices () to restrict it),
  * parameters through setters, segment () for the point indices and the part of every selected description.
  *
  * See recoverAndSelect () for the algorithm and docs/segmentation.md. Lengths are in the cloud's units. By
  * default the distance threshold is estimated from the image's noise, which suits millimetre scans; for
  * Kinect-class clouds use setParameters (RecoverAndSelectParameters::forKinect ()), or set the threshold with
  * setDistanceThreshold ().
  * \tparam PointT a point type with x, y, z
  */
template <typename PointT>
class SuperquadricSegmentation : public pcl::PCLBase<PointT>
{
public:
  using PointCloud = pcl::PointCloud<PointT>;
  using PointCloudConstPtr = typename PointCloud::ConstPtr;
  using Families = std::vector<std::shared_ptr<const PartModelFamily>>;
  using ProgressCallback = std::function<void (const RecoverAndSelectProgress &)>;

  /** \brief Segmentation with planes (the seeds' family) and superquadrics. */
  SuperquadricSegmentation ();

  /** \brief Set all parameters at once (e.g. RecoverAndSelectParameters::forKinect ()). */
  void setParameters (const RecoverAndSelectParameters &parameters) { parameters_ = parameters; }
  /** \brief Get all parameters. */
  const RecoverAndSelectParameters &getParameters () const { return parameters_; }

  /** \brief Set the distance between seed windows.
    * \param[in] pixels default 10; >= 1 */
  void setSeedSpacing (int pixels) { parameters_.seed_spacing = pixels; }
  /** \brief Get the distance between seed windows, pixels. */
  int getSeedSpacing () const { return parameters_.seed_spacing; }

  /** \brief Set the side of a seed window.
    * \param[in] pixels default 5; >= 2 */
  void setSeedWindow (int pixels) { parameters_.seed_window = pixels; }
  /** \brief Get the side of a seed window, pixels. */
  int getSeedWindow () const { return parameters_.seed_window; }

  /** \brief Set the largest point-to-model distance of a description's points (tau).
    * \param[in] threshold cloud units, >= 0; 0 (the default) = estimated from the image's noise */
  void setDistanceThreshold (double threshold) { parameters_.distance_threshold = threshold; }
  /** \brief Get the distance threshold as set (0 = estimate); see getUsedDistanceThreshold (). */
  double getDistanceThreshold () const { return parameters_.distance_threshold; }

  /** \brief Set the radius of the edge-preserving smoothing of quantised depth done before segmenting
    * (RecoverAndSelectParameters::smooth_radius). It acts only on clouds whose depth is detected as quantised
    * (Kinect-class sensors) and helps where their depth steps exceed the distance threshold.
    * \param[in] pixels range [0, 50]; 0 (the default) = off */
  void setSmoothingRadius (int pixels) { parameters_.smooth_radius = pixels; }
  /** \brief Get the radius of the smoothing of quantised depth, pixels (0 = off). */
  int getSmoothingRadius () const { return parameters_.smooth_radius; }

  /** \brief Set the smallest part kept.
    * \param[in] points default 50; >= 1 */
  void setMinRegionSize (int points) { parameters_.min_region_size = points; }
  /** \brief Get the smallest part kept, points. */
  int getMinRegionSize () const { return parameters_.min_region_size; }

  /** \brief Set the part model families, the seeds' family first (default: PlaneFamily, SuperquadricFamily). */
  void setFamilies (const Families &families) { families_ = families; }
  /** \brief Get the part model families. */
  const Families &getFamilies () const { return families_; }

  /** \brief Set a progress callback (stage, descriptions alive, points explained); called from the calling
    * thread. */
  void setProgressCallback (const ProgressCallback &callback) { progress_ = callback; }

  /** \brief Segment the input.
    * \param[out] clusters the indices (into the input cloud) of each part's points
    * \param[out] parts the parts, index-aligned with clusters; part.label is the index + 1
    * \return false (with a PCL_ERROR) when the input is missing, not organized, or has no valid point
    */
  bool
  segment (std::vector<pcl::PointIndices> &clusters, std::vector<SuperquadricPart> &parts);

  /** \brief After segment (): a label per input point (0 = unassigned, else the part's label). */
  const std::vector<std::uint32_t> &getLabels () const { return labels_; }

  /** \brief After segment (): the input as a labelled cloud, as PCL's segmenters give it (LCCPSegmentation,
    * SupervoxelClustering::getLabeledCloud): the input's points, width, height, header and sensor pose, each point
    * with its part's label (0 = unassigned, also every point outside the indices and every invalid point).
    * \return an empty cloud before segment () or after a failed one */
  pcl::PointCloud<pcl::PointXYZL>::Ptr
  getLabelledCloud () const;

  /** \brief After segment (): the distance threshold used (estimated or set; cloud units). */
  double getUsedDistanceThreshold () const { return used_threshold_; }

  /** \brief After segment (): the image's noise estimate (cloud units; the median RMS residual of local quadric
    * surfaces fitted to 9 x 9 pixel windows). */
  double getNoiseEstimate () const { return noise_; }

  /** \brief After segment (): the depth step at the median depth when the cloud's depth is quantised (a Kinect's
    * disparity steps, measured along the sensor's z axis from sensor_origin_ / sensor_orientation_; see
    * depth_quantisation.h), else 0 (cloud units). The estimated threshold is then at least
    * threshold_noise_factor x depth_step_noise_factor x this step (2.5 steps with the defaults). */
  double getDepthStep () const { return depth_step_; }

  /** \brief After segment (): the number of points the smoothing of quantised depth moved (0 when off or when the
    * depth is not quantised). */
  std::size_t getSmoothedPointCount () const { return smoothed_points_; }

protected:
  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;
  using pcl::PCLBase<PointT>::use_indices_;
  using pcl::PCLBase<PointT>::initCompute;
  using pcl::PCLBase<PointT>::deinitCompute;

private:
  RecoverAndSelectParameters parameters_;
  Families families_;
  ProgressCallback progress_;
  std::vector<std::uint32_t> labels_;
  double used_threshold_ {0.0};
  double noise_ {0.0};
  double depth_step_ {0.0};
  std::size_t smoothed_points_ {0};
};

} // namespace superquadric
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl/superquadric/segmentation/impl/superquadric_segmentation.hpp>
#endif
