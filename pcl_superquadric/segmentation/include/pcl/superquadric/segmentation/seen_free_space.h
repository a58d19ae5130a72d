/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/segmentation/recover_and_select.h>

#include <Eigen/Core>

#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief Options of seenFreeSpace(). */
struct SeenFreeSpaceOptions
{
  /** How many pixels outward from the region's outline are examined. */
  int rings {3};
  /** Samples along each examined pixel's ray. */
  int samples_per_ray {5};
  /** At most this many points are returned (an evenly strided, deterministic subset). */
  int max_points {800};
  /** The samples stop this far (cloud units) in front of what the pixel observed: its noise. */
  double tolerance {0.0};
};

/** \brief Points in the space a range image saw through, beside one of its regions: a solid fitted to the region
  * should not contain them.
  *
  * A pixel's ray is empty up to the point it observed. From every pixel on the region's outline (one with a
  * 4-neighbour outside the region), the pixels outward in that direction are examined, up to options.rings of them;
  * the walk stops at the image border, an invalid pixel (a shadow, missing data) or a pixel of the region. Along
  * each examined pixel's ray, options.samples_per_ray points are placed evenly from the outline point's range minus
  * the region's depth scale to the smaller of the observed range and the outline point's range plus that scale,
  * less options.tolerance. The depth scale is twice the RMS distance of the region's points from their centroid.
  * Whatever lies beside the region (the background, a touching part, an occluder in front), the segment of its ray
  * in front of it was seen empty: a solid reaching past the region's silhouette there fills it, one that goes on
  * behind an occluder does not.
  * \param[in] grid the image (its sensor_origin gives the rays)
  * \param[in] owner per pixel, the region it belongs to, or a negative value for none (grid size)
  * \param[in] region the region's value in \a owner
  * \param[in] members the region's pixels (indices into the grid)
  * \param[in] options see SeenFreeSpaceOptions
  * \return 3xM points; none when the arguments are inconsistent or the region is smaller than 3 points
  */
Eigen::Matrix3Xd
seenFreeSpace (const OrganizedPoints &grid, const std::vector<int> &owner, int region, const std::vector<int> &members,
               const SeenFreeSpaceOptions &options);

} // namespace superquadric
} // namespace pcl
