/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 * Explicit instantiations for the common point types (PCL style).
 */
#include <pcl/superquadric/segmentation/superquadric_segmentation.h>
#include <pcl/superquadric/segmentation/impl/superquadric_segmentation.hpp>

#include <pcl/point_types.h>

template class pcl::superquadric::SuperquadricSegmentation<pcl::PointXYZ>;
template class pcl::superquadric::SuperquadricSegmentation<pcl::PointXYZI>;
template class pcl::superquadric::SuperquadricSegmentation<pcl::PointXYZL>;
template class pcl::superquadric::SuperquadricSegmentation<pcl::PointXYZRGB>;
template class pcl::superquadric::SuperquadricSegmentation<pcl::PointXYZRGBA>;
template class pcl::superquadric::SuperquadricSegmentation<pcl::PointNormal>;
template class pcl::superquadric::SuperquadricSegmentation<pcl::PointXYZRGBNormal>;
