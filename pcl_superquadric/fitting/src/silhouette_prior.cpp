/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/superquadric/common/math_utils.h>
#include <pcl/superquadric/fitting/silhouette_prior.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <vector>

namespace pcl
{
namespace superquadric
{
namespace
{
/** Outline points ending the part that a side needs, and the fraction of its outline points that must end it. */
constexpr int kMinEndingOutlinePoints = 3;
constexpr double kMinEndingFraction = 0.5;
/** The band at the points' extreme along a direction whose outline points decide that side, in half extents. */
constexpr double kExtremeBand = 0.25;

bool
decided (int ending, int count)
{
  return ending >= kMinEndingOutlinePoints && static_cast<double> (ending) >= kMinEndingFraction * count;
}
} // namespace

SilhouettePrior::SilhouettePrior (const Eigen::Matrix3Xd &points, const Eigen::Vector3d &view_point,
                                  const PartOutline &outline, double margin, double weight)
{
  if (points.cols () < 3 || !(weight > 0.0) || !std::isfinite (weight) || !(margin >= 0.0) || !std::isfinite (margin) ||
      !points.allFinite () || !view_point.allFinite () || !outline.consistent () || outline.points.cols () == 0)
    return;
  const Eigen::Vector3d centre = points.rowwise ().mean ();
  const Eigen::Vector3d sight = centre - view_point;
  const double distance = sight.norm ();
  const Eigen::Matrix3Xd centred = points.colwise () - centre;
  const double spread = std::sqrt (centred.squaredNorm () / static_cast<double> (points.cols ()));
  if (!(spread > 0.0) || !(distance > 1e-9 * spread))
    return;
  const Eigen::Vector3d direction = sight / distance;
  const Eigen::Matrix3Xd across = centred - direction * (direction.transpose () * centred);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig (across * across.transpose ());
  const Eigen::Vector3d major = eig.eigenvectors ().col (2);
  across_[0] = major;
  across_[1] = direction.cross (major).normalized ();

  std::vector<double> values (static_cast<std::size_t> (points.cols ()));
  for (int j = 0; j < kDirections; ++j)
  {
    const std::size_t k = static_cast<std::size_t> (j);
    for (Eigen::Index i = 0; i < points.cols (); ++i)
      values[static_cast<std::size_t> (i)] = across_[k].dot (across.col (i));
    const std::pair<double, double> interval = robustInterval (values);
    const double half_extent = 0.5 * (interval.second - interval.first);
    const double offset = across_[k].dot (centre);
    // A side is decided by the outline points in a band at the points' extreme that way.
    const double band = kExtremeBand * 0.5 * (interval.second - interval.first);
    int upper_count = 0, upper_ending = 0, lower_count = 0, lower_ending = 0;
    for (Eigen::Index i = 0; i < outline.points.cols (); ++i)
    {
      const double x = across_[k].dot (outline.points.col (i) - centre);
      const bool ending = outline.ends[static_cast<std::size_t> (i)] != 0;
      if (x >= interval.second - band)
      {
        ++upper_count;
        upper_ending += ending;
      }
      if (x <= interval.first + band)
      {
        ++lower_count;
        lower_ending += ending;
      }
    }
    upper_[k] = decided (upper_ending, upper_count);
    lower_[k] = decided (lower_ending, lower_count);
    high_[k] = offset + interval.second + margin * half_extent;
    low_[k] = offset + interval.first - margin * half_extent;
    active_ = active_ || upper_[k] || lower_[k];
  }
  weight_ = weight;
}

double
SilhouettePrior::residual (int direction, const Superquadric &model, double point_count,
                           Superquadric::ParameterVector *gradient) const
{
  if (gradient)
    gradient->setZero ();
  if (!active_ || !(point_count > 0.0) || direction < 0 || direction >= kDirections)
    return 0.0;
  const std::size_t j = static_cast<std::size_t> (direction);
  const Eigen::Vector3d &v = across_[j];
  const Eigen::Vector3d u = model.getRotation ().transpose () * v;
  const Eigen::Vector3d size = model.getSize ();
  const Eigen::Vector3d scaled = u.cwiseProduct (size);
  const double half = scaled.norm ();
  const double centre = v.dot (model.getTranslation ());
  double excess = 0.0, sides = 0.0, translation = 0.0;
  if (upper_[j] && centre + half > high_[j])
  {
    excess += centre + half - high_[j];
    sides += 1.0;
    translation += 1.0;
  }
  if (lower_[j] && centre - half < low_[j])
  {
    excess += low_[j] - (centre - half);
    sides += 1.0;
    translation -= 1.0;
  }
  if (!(excess > 0.0))
    return 0.0;
  const double factor = std::sqrt (weight_ * point_count);
  if (gradient && half > 0.0)
  {
    // As DepthPrior: d h / d a_k = a_k u_k^2 / h, d h / d w = (A^2 u) x u / h; the centre moves the extent along v.
    gradient->head<3> () = factor * sides * scaled.cwiseProduct (u) / half;
    gradient->segment<3> (5) = factor * translation * v;
    gradient->tail<3> () = factor * sides * scaled.cwiseProduct (size).cross (u) / half;
  }
  return factor * excess;
}

double
SilhouettePrior::squaredCost (const Superquadric &model, double point_count) const
{
  double total = 0.0;
  for (int j = 0; j < kDirections; ++j)
  {
    const double r = residual (j, model, point_count);
    total += r * r;
  }
  return total;
}

} // namespace superquadric
} // namespace pcl
