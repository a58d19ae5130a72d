/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 * Explicit instantiations for the common point types (PCL style).
 */
#include <pcl/superquadric/fitting/sample_consensus_model_superquadric.h>
#include <pcl/superquadric/fitting/impl/sample_consensus_model_superquadric.hpp>

#include <pcl/point_types.h>

template class pcl::superquadric::SampleConsensusModelSuperquadric<pcl::PointXYZ>;
template class pcl::superquadric::SampleConsensusModelSuperquadric<pcl::PointXYZI>;
template class pcl::superquadric::SampleConsensusModelSuperquadric<pcl::PointXYZRGB>;
template class pcl::superquadric::SampleConsensusModelSuperquadric<pcl::PointXYZRGBA>;
template class pcl::superquadric::SampleConsensusModelSuperquadric<pcl::PointXYZL>;
template class pcl::superquadric::SampleConsensusModelSuperquadric<pcl::PointNormal>;
template class pcl::superquadric::SampleConsensusModelSuperquadric<pcl::PointXYZRGBNormal>;
