/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/point_types.h>
#include <pcl/superquadric/superquadric.h>
#include <pcl/point_cloud.h>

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

/** \brief Load a superquadric PCD file, validating every part (finite values, positive sizes and
  * exponents, the required fields present).
  * \param[in] path file name
  * \param[out] parts the parts, in file order
  * \param[out] error the reason, when false is returned
  * \return true on success
  */
bool
loadSuperquadricPCD (const std::string &path, std::vector<SuperquadricPart> &parts, std::string &error);

/** \brief Save parts as a binary superquadric PCD file, atomically (temporary file, then rename), so a
  * failure never leaves a half-written or clobbered file.
  * \return true on success; \a error says why otherwise
  */
bool
saveSuperquadricPCD (const std::string &path, const std::vector<SuperquadricPart> &parts, std::string &error);

} // namespace superquadric
} // namespace pcl
