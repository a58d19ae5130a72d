/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <pcl/superquadric/fitting/part_outline.h>
#include <pcl/superquadric/common/superquadric.h>

#include <Eigen/Core>

#include <array>

namespace pcl
{
namespace superquadric
{
/** \brief A prior on how far a solid seen from one side reaches across the line of sight: not past the outline of
  * its points' region where the part visibly ends.
  *
  * Fitted by distance alone, the surface a range image shows of a part is explained about as well by a far larger
  * solid whose flank passes through the same points: a figurine's torso (27 x 19 x 28 mm) came out 39 x 59 x 41 mm,
  * reaching behind the limbs around it. Where the region's outline shows that the part ends (PartOutline: the
  * background seen past it, or another part's surface beginning), the solid ends too; where something nearer
  * covers the part, or there is no data, the part may go on unseen and the prior says nothing.
  *
  * Across the line of sight (view point to the points' centroid) the points' two principal directions give four
  * sides. A side is constrained when at least 3 of the outline points that lie that way from the centroid (within
  * 45 degrees), and at least half of them, end the part. There the solid's half extent (of the ellipsoid of its
  * semi-axes, as in DepthPrior) may reach the points' own extent (1st or 99th percentile) plus \a margin times
  * their half extent along that direction; beyond it the fit pays \a weight times the number of points times the
  * excess squared.
  *
  * Immutable after construction; every method is const and thread-safe.
  */
class SilhouettePrior
{
public:
  /** \brief Directions across the line of sight, each with two sides. */
  static constexpr int kDirections = 2;

  /** \brief An inactive prior (every residual is 0). */
  SilhouettePrior () = default;

  /** \brief The prior for \a points seen from \a view_point with their region's \a outline.
    * \param[in] points 3xN points (any frame)
    * \param[in] view_point the sensor's position in the same frame
    * \param[in] outline the region's outline in the same frame (PartOutline::consistent())
    * \param[in] margin the allowance beyond the points' extent, times their half extent (>= 0)
    * \param[in] weight the weight of the squared excess, per point (>= 0; 0 = inactive)
    * Inactive when no side is constrained, the view point coincides with the centroid or there are fewer than 3
    * points.
    */
  SilhouettePrior (const Eigen::Matrix3Xd &points, const Eigen::Vector3d &view_point, const PartOutline &outline,
                   double margin, double weight);

  /** \brief True when it adds to a fit's cost. */
  bool
  active () const
  {
    return active_;
  }

  /** \brief The unit direction across the line of sight of \a direction (0: the points' major one, 1: minor). */
  const Eigen::Vector3d &
  across (int direction) const
  {
    return across_[static_cast<std::size_t> (direction)];
  }

  /** \brief Whether the side along +across (\a direction) (\a positive) or -across (\a direction) is constrained. */
  bool
  constrained (int direction, bool positive) const
  {
    return (positive ? upper_ : lower_)[static_cast<std::size_t> (direction)];
  }

  /** \brief The highest position along across (\a direction) without cost, where constrained. */
  double
  upperLimit (int direction) const
  {
    return high_[static_cast<std::size_t> (direction)];
  }

  /** \brief The lowest position along across (\a direction) without cost, where constrained. */
  double
  lowerLimit (int direction) const
  {
    return low_[static_cast<std::size_t> (direction)];
  }

  /** \brief The residual of \a direction for a fit over \a point_count points: sqrt (weight x N) times how far the
    * solid reaches past the limits of its constrained sides; optionally its gradient in the fitter's parameter
    * layout (a1 a2 a3 e1 e2 tx ty tz and a local rotation increment w, the rotation becoming R exp ([w]x)). */
  double
  residual (int direction, const Superquadric &model, double point_count,
            Superquadric::ParameterVector *gradient = nullptr) const;

  /** \brief The sum of the squared residuals of every direction. */
  double
  squaredCost (const Superquadric &model, double point_count) const;

private:
  bool active_ {false};
  double weight_ {0.0};
  std::array<Eigen::Vector3d, kDirections> across_ {};
  std::array<double, kDirections> low_ {};
  std::array<double, kDirections> high_ {};
  std::array<bool, kDirections> lower_ {};
  std::array<bool, kDirections> upper_ {};
};

} // namespace superquadric
} // namespace pcl
