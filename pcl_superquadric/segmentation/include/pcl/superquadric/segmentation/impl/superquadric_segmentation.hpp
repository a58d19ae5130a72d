/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/segmentation/superquadric_segmentation.h>

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>

namespace pcl
{
namespace superquadric
{
template <typename PointT>
SuperquadricSegmentation<PointT>::SuperquadricSegmentation ()
  : families_ {std::make_shared<PlaneFamily> (), std::make_shared<SuperquadricFamily> ()}
{}

template <typename PointT>
bool
SuperquadricSegmentation<PointT>::segment (std::vector<pcl::PointIndices> &clusters,
                                           std::vector<SuperquadricPart> &parts)
{
  clusters.clear ();
  parts.clear ();
  labels_.clear ();
  if (!input_)
  {
    PCL_ERROR ("[pcl::superquadric::SuperquadricSegmentation::segment] No input cloud given.\n");
    return false;
  }
  if (!input_->isOrganized ())
  {
    PCL_ERROR ("[pcl::superquadric::SuperquadricSegmentation::segment] The input cloud is not organized "
               "(height = 1); recover-and-select grows regions over image neighbours and needs a range image "
               "(an organized cloud, width x height).\n");
    return false;
  }
  if (!initCompute ())
    return false;
  OrganizedPoints grid;
  grid.width = static_cast<int> (input_->width);
  grid.height = static_cast<int> (input_->height);
  grid.points.resize (input_->size ());
  grid.valid.assign (input_->size (), 0);
  // The sensor pose: depth is measured along the sensor's z axis (for the detection of quantised depth).
  grid.sensor_origin = input_->sensor_origin_.template head<3> ().template cast<double> ();
  grid.sensor_axis = (input_->sensor_orientation_.template cast<double> () * Eigen::Vector3d::UnitZ ());
  auto take = [&] (std::size_t i) {
    const PointT &p = (*input_)[i];
    if (pcl::isXYZFinite (p))
    {
      grid.points[i] = Eigen::Vector3d (p.x, p.y, p.z);
      grid.valid[i] = 1;
    }
  };
  if (use_indices_ && indices_)
    for (const pcl::index_t i : *indices_)
      take (static_cast<std::size_t> (i));
  else
    for (std::size_t i = 0; i < input_->size (); ++i)
      take (i);
  RecoverAndSelectResult result;
  std::string error;
  const bool ok = recoverAndSelect (grid, families_, parameters_, result, error, progress_);
  deinitCompute ();
  if (!ok)
  {
    PCL_ERROR ("[pcl::superquadric::SuperquadricSegmentation::segment] %s.\n", error.c_str ());
    return false;
  }
  used_threshold_ = result.distance_threshold;
  noise_ = result.noise;
  depth_step_ = result.depth_step;
  smoothed_points_ = result.smoothed_points;
  labels_ = std::move (result.labels);
  for (std::size_t k = 0; k < result.parts.size (); ++k)
  {
    const RecoveredPart &r = result.parts[k];
    pcl::PointIndices indices;
    indices.header = input_->header;
    indices.indices.assign (r.indices.begin (), r.indices.end ());
    clusters.push_back (std::move (indices));
    SuperquadricPart part = r.model->toPart ();
    part.label = static_cast<std::uint32_t> (k + 1);
    part.support = static_cast<std::uint32_t> (r.indices.size ());
    part.fit_error = static_cast<float> (r.rms_distance);
    parts.push_back (part);
  }
  return true;
}

template <typename PointT>
pcl::PointCloud<pcl::PointXYZL>::Ptr
SuperquadricSegmentation<PointT>::getLabelledCloud () const
{
  pcl::PointCloud<pcl::PointXYZL>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZL>);
  if (!input_ || labels_.size () != input_->size ())
    return cloud;
  cloud->resize (input_->size ());
  for (std::size_t i = 0; i < input_->size (); ++i)
  {
    pcl::PointXYZL &q = (*cloud)[i];
    const PointT &p = (*input_)[i];
    q.x = p.x;
    q.y = p.y;
    q.z = p.z;
    q.label = labels_[i];
  }
  cloud->width = input_->width;
  cloud->height = input_->height;
  cloud->is_dense = input_->is_dense;
  cloud->header = input_->header;
  cloud->sensor_origin_ = input_->sensor_origin_;
  cloud->sensor_orientation_ = input_->sensor_orientation_;
  return cloud;
}

} // namespace superquadric
} // namespace pcl
