/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/fitting/part_outline.h>
#include <pcl/superquadric/segmentation/recover_and_select.h>

#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief The outline of one region of an organized image (PartOutline).
  *
  * A pixel of the region is on its outline when one of its 4 image neighbours is not in the region. Outward from it
  * in that direction up to \a reach pixels are examined. The part ends there when the first decisive one is a valid
  * pixel farther from the sensor by more than \a jump (the background seen past the part) or a pixel of another
  * region not nearer by more than \a tolerance (where another part's surface begins). It does not when that pixel
  * is nearer (something in front covers the part), invalid (a shadow, missing data), of the region itself or
  * beyond the image border, or when nothing decides within reach. Unassigned pixels within \a jump of the outline
  * point's range (stray points of the same surface) are passed over. An outline point ends the part when one of
  * its directions does.
  * \param[in] grid the image (its sensor_origin gives the ranges)
  * \param[in] owner per pixel, the region it belongs to, or a negative value for none (grid size)
  * \param[in] region the region's value in \a owner
  * \param[in] members the region's pixels (indices into the grid)
  * \param[in] jump the least range difference that is a depth jump (cloud units, > 0)
  * \param[in] tolerance how much nearer another region's pixel may be and still end the part ([0, jump])
  * \param[in] reach how many pixels outward to examine (>= 1)
  * \return the outline; empty when the arguments are inconsistent
  */
PartOutline
regionOutline (const OrganizedPoints &grid, const std::vector<int> &owner, int region,
               const std::vector<int> &members, double jump, double tolerance, int reach = 3);

} // namespace superquadric
} // namespace pcl
