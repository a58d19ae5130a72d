/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/superquadric/common/superquadric.h>

#include <Eigen/Core>

namespace pcl
{
namespace superquadric
{
/** \brief A prior on how deep a solid seen from one side is along the line of sight
  * (docs/segmentation.md#fitting-a-part-seen-from-one-side).
  *
  * A range image shows the side of a part that faces the sensor. Fitted by distance alone, such a surface is
  * explained about as well by a far deeper solid whose front passes through the same points: nothing in the points
  * says where the back is. The prior says what a viewer assumes: the unseen extent is not larger than the seen one.
  * Its cap on the solid's half extent along the line of sight is the larger of
  * - \a ratio times the points' smaller half extent across the line of sight (a limb seen from the side: its
  *   radius; a torso seen from the front: half its width), and
  * - the points' own (full) extent along the line of sight: a surface that itself recedes (a box seen over a
  *   corner) shows that the solid's half depth is at least half of it; the cap allows twice that.
  * Extents are measured between the 1st and 99th percentiles. The solid's half extent along a direction is taken
  * as that of the ellipsoid with its semi-axes, sqrt (sum_k (a_k u_k)^2) with u the direction in the local frame:
  * exact along the axes, an underestimate for a box-like solid seen along a diagonal (by up to sqrt (3)). Beyond
  * the cap, the fit pays \a weight times the number of points times the excess squared: with weight 1, a solid
  * 1 mm too deep costs as much as every point 1 mm off its surface.
  *
  * Immutable after construction; every method is const and thread-safe.
  */
class DepthPrior
{
public:
  /** \brief An inactive prior (residual() is always 0). */
  DepthPrior () = default;

  /** \brief The prior for \a points seen from \a view_point. Inactive when the view point coincides with the
    * points' centroid or there are fewer than 3 points.
    * \param[in] points 3xN points (any frame)
    * \param[in] view_point the sensor's position in the same frame
    * \param[in] ratio the cap across the line of sight, times the points' smaller half extent there (> 0)
    * \param[in] weight the weight of the squared excess, per point (>= 0; 0 = inactive)
    */
  DepthPrior (const Eigen::Matrix3Xd &points, const Eigen::Vector3d &view_point, double ratio, double weight);

  /** \brief True when it adds to a fit's cost. */
  bool
  active () const
  {
    return active_;
  }

  /** \brief The unit direction of the line of sight (view point to the points' centroid). */
  const Eigen::Vector3d &
  direction () const
  {
    return direction_;
  }

  /** \brief The largest half extent along the line of sight without cost. */
  double
  cap () const
  {
    return cap_;
  }

  /** \brief The solid's half extent along the line of sight (of the ellipsoid with its semi-axes). */
  double
  halfDepth (const Superquadric &model) const;

  /** \brief \a model brought within the cap, as a start for a fit: the semi-axes that contribute most to its half
    * depth shortened (down to \a min_size) until it is the cap, and the centre moved towards the sensor by what
    * the half depth lost, so that the side facing the sensor stays about where it was. A stiff prior would
    * otherwise pull a fit started far too deep into a poor local minimum (flattened or tilted). \a model itself
    * when the prior is inactive or the model already within the cap.
    * \param[in] model the start
    * \param[in] min_size the smallest semi-axis allowed (the fit's bound) */
  Superquadric
  withinCap (const Superquadric &model, double min_size) const;

  /** \brief The residual sqrt (weight x N) x max (0, halfDepth - cap) for a fit over \a point_count points, and
    * optionally its gradient in the fitter's parameter layout (a1 a2 a3 e1 e2 tx ty tz and a local rotation
    * increment w, the rotation becoming R exp ([w]x)).
    */
  double
  residual (const Superquadric &model, double point_count, Superquadric::ParameterVector *gradient = nullptr) const;

private:
  bool active_ {false};
  Eigen::Vector3d direction_ {Eigen::Vector3d::UnitZ ()};
  double cap_ {0.0};
  double weight_ {0.0};
};

} // namespace superquadric
} // namespace pcl
