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
  /** \brief The superquadric (for a plane patch: see PartModelType::PLANE). */
  Superquadric model;
  /** \brief Part label, matching the \c label of its points in a segmented cloud; unique within a scene. */
  std::uint32_t label {0};
  /** \brief Number of points supporting the part. */
  std::uint32_t support {0};
  /** \brief RMS radial distance of the supporting points (cloud units). */
  float fit_error {0.0f};
  /** \brief Superquadric or plane patch. Default SUPERQUADRIC. */
  PartModelType type {PartModelType::SUPERQUADRIC};
};

/** \brief Part to PCD point. */
PointSuperquadric
toPoint (const SuperquadricPart &part);

/** \brief PCD point to part.
  * \param[in] point the PCD point
  * \param[out] part the part (may be partly written on failure)
  * \param[out] why the reason when false is returned (optional)
  * \return false when the point has a non-finite or out-of-range value */
bool
fromPoint (const PointSuperquadric &point, SuperquadricPart &part, std::string *why = nullptr);

/** \brief Parts to a cloud (width = number of parts, height = 1). */
pcl::PointCloud<PointSuperquadric>
toCloud (const std::vector<SuperquadricPart> &parts);

} // namespace superquadric
} // namespace pcl
