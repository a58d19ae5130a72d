/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/common/point_types.h>
#include <pcl/superquadric/common/superquadric.h>
#include <pcl/point_cloud.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief A superquadric with the bookkeeping a scene part carries in a PCD file. */
struct SuperquadricPart
{
  Superquadric model;
  std::uint32_t label {0};
  std::uint32_t support {0};
  float fit_error {0.0f};
  PartModelType type {PartModelType::SUPERQUADRIC};
};

/** \brief Part to PCD point. */
PointSuperquadric
toPoint (const SuperquadricPart &part);

/** \brief PCD point to part. \return false when the point has a non-finite or out-of-range value. */
bool
fromPoint (const PointSuperquadric &point, SuperquadricPart &part, std::string *why = nullptr);

/** \brief Parts to a cloud (width = number of parts, height = 1). */
pcl::PointCloud<PointSuperquadric>
toCloud (const std::vector<SuperquadricPart> &parts);

} // namespace superquadric
} // namespace pcl
