/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/common/point_tests.h>
#include <pcl/point_cloud.h>
#include <pcl/types.h>

#include <Eigen/Core>

namespace pcl
{
namespace superquadric
{
/** \brief The finite points of a cloud (or of the given indices) as a 3xN matrix for SuperquadricFitter.
  * NaN points of organized clouds are skipped.
  * \param[in] cloud the input cloud
  * \param[in] indices indices into \a cloud; all points when null
  */
template <typename PointT>
Eigen::Matrix3Xd
toPointMatrix (const pcl::PointCloud<PointT> &cloud, const pcl::Indices *indices = nullptr)
{
  const std::size_t n = indices ? indices->size () : cloud.size ();
  Eigen::Matrix3Xd points (3, n);
  Eigen::Index count = 0;
  for (std::size_t k = 0; k < n; ++k)
  {
    const PointT &p = cloud[indices ? static_cast<std::size_t> ((*indices)[k]) : k];
    if (pcl::isXYZFinite (p))
      points.col (count++) = Eigen::Vector3d (p.x, p.y, p.z);
  }
  points.conservativeResize (3, count);
  return points;
}

} // namespace superquadric
} // namespace pcl
