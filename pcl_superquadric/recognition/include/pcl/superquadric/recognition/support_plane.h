/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/common/superquadric_part.h>

#include <Eigen/Core>

#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief The plane a scene's objects rest on, as a segmentation describes it (beyond the paper). */
struct SupportPlane
{
  /** \brief Unit normal, pointing to the side the scene's other parts are on (up, for a table). */
  Eigen::Vector3d normal {Eigen::Vector3d::UnitZ ()};
  /** \brief A point of the plane (the plane part's centroid), in the parts' frame and units. */
  Eigen::Vector3d point {Eigen::Vector3d::Zero ()};
  /** \brief The plane part's label. */
  std::uint32_t label {0};
  /** \brief The plane part's support (number of points). */
  std::uint32_t support {0};
};

/** \brief Find the support plane among a scene's parts: the plane part (PartModelType::PLANE) with the most
  * points, when it holds at least \a min_fraction of the points of all parts together (a table or a floor, not a
  * plane strip on the side of a limb). Its normal (the plane's local z axis) is turned to the side where the
  * centres of the superquadric parts lie, weighted by their points (at least 1 each): objects stand on a table's
  * upper side, whatever the sensor's pose. Ties go to the earlier part. Deterministic. See
  * docs/recognition.md#support-plane.
  * \param[in] parts the scene's parts (e.g. pcl_sq_segment's output)
  * \param[out] plane the support plane, when found
  * \param[in] min_fraction the least share of all the parts' points the plane must hold, in (0, 1]
  * \return false when there is no such plane, when no superquadric part says which side is up, or when
  * \a min_fraction is outside (0, 1]
  */
bool
findSupportPlane (const std::vector<SuperquadricPart> &parts, SupportPlane &plane, double min_fraction = 0.2);

} // namespace superquadric
} // namespace pcl
