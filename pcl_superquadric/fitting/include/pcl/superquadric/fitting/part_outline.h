/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief The outline of a part's region in a range image: the region's points that have an image neighbour outside
  * it, and for each whether the part visibly ends there: outward, the sensor sees past it (a farther surface) or
  * another part's surface begins at about the same range or farther. Where it does not (a nearer surface covers
  * it, a shadow, missing data, the image border), the part may go on unseen. regionOutline() (region_outline.h)
  * computes it from an organized image. */
struct PartOutline
{
  /** 3xM outline points, in the points' frame. */
  Eigen::Matrix3Xd points {3, 0};
  /** One flag per outline point: 1 = the part visibly ends there. */
  std::vector<std::uint8_t> ends;

  /** \brief True when it is usable: as many flags as points, every point finite. */
  bool
  consistent () const
  {
    return static_cast<std::size_t> (points.cols ()) == ends.size () && points.allFinite ();
  }
};

} // namespace superquadric
} // namespace pcl
