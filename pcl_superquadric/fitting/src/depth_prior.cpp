/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/superquadric/fitting/depth_prior.h>
#include <pcl/superquadric/common/math_utils.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace pcl
{
namespace superquadric
{
namespace
{
/** Half the distance between the 1st and 99th percentiles of \a values (reordered). */
double
robustHalfExtent (std::vector<double> &values)
{
  const std::pair<double, double> interval = robustInterval (values);
  return 0.5 * (interval.second - interval.first);
}
} // namespace

DepthPrior::DepthPrior (const Eigen::Matrix3Xd &points, const Eigen::Vector3d &view_point, double ratio,
                        double weight)
{
  if (points.cols () < 3 || !(weight > 0.0) || !(ratio > 0.0) || !std::isfinite (weight) || !std::isfinite (ratio) ||
      !points.allFinite () || !view_point.allFinite ())
    return;
  const Eigen::Vector3d centre = points.rowwise ().mean ();
  const Eigen::Vector3d sight = centre - view_point;
  const double distance = sight.norm ();
  const double spread = std::sqrt ((points.colwise () - centre).squaredNorm () / static_cast<double> (points.cols ()));
  if (!(distance > 1e-9 * std::max (spread, 1e-300)) || !(spread > 0.0))
    return;
  direction_ = sight / distance;

  // The points across the line of sight: their two principal directions there.
  const Eigen::Matrix3Xd centred = points.colwise () - centre;
  const Eigen::RowVectorXd along = direction_.transpose () * centred;
  const Eigen::Matrix3Xd across = centred - direction_ * along;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig (across * across.transpose ());
  std::vector<double> values (static_cast<std::size_t> (points.cols ()));
  double smaller_half_extent = std::numeric_limits<double>::infinity ();
  for (int k = 1; k < 3; ++k) // eigenvalues ascending: 0 is the line of sight's (about zero)
  {
    const Eigen::RowVectorXd projection = eig.eigenvectors ().col (k).transpose () * across;
    for (Eigen::Index i = 0; i < points.cols (); ++i)
      values[static_cast<std::size_t> (i)] = projection[i];
    smaller_half_extent = std::min (smaller_half_extent, robustHalfExtent (values));
  }
  for (Eigen::Index i = 0; i < points.cols (); ++i)
    values[static_cast<std::size_t> (i)] = along[i];
  const double own_depth = 2.0 * robustHalfExtent (values);
  cap_ = std::max (ratio * smaller_half_extent, own_depth);
  weight_ = weight;
  active_ = cap_ > 0.0 && std::isfinite (cap_);
}

double
DepthPrior::halfDepth (const Superquadric &model) const
{
  const Eigen::Vector3d u = model.getRotation ().transpose () * direction_;
  return u.cwiseProduct (model.getSize ()).norm ();
}

Superquadric
DepthPrior::withinCap (const Superquadric &model, double min_size) const
{
  const double half_depth = halfDepth (model);
  if (!active_ || !(half_depth > cap_))
    return model;
  const Eigen::Vector3d u = model.getRotation ().transpose () * direction_;
  Eigen::Vector3d size = model.getSize ();
  // Axes by decreasing contribution (a_k u_k)^2 to the squared half depth.
  std::array<int, 3> order {0, 1, 2};
  std::sort (order.begin (), order.end (), [&] (int i, int j) {
    const double ci = size[i] * u[i], cj = size[j] * u[j];
    return ci * ci > cj * cj || (ci * ci == cj * cj && i < j);
  });
  for (const int k : order)
  {
    double others = 0.0;
    for (int j = 0; j < 3; ++j)
      if (j != k)
        others += std::pow (size[j] * u[j], 2);
    const double room = cap_ * cap_ - others;
    if (std::abs (u[k]) < 1e-12)
      continue;
    size[k] = std::max (min_size, std::min (size[k], room > 0.0 ? std::sqrt (room) / std::abs (u[k]) : 0.0));
    if (room > 0.0)
      break;
  }
  Superquadric out = model;
  out.setSize (size);
  out.setTranslation (model.getTranslation () - (half_depth - halfDepth (out)) * direction_);
  return out;
}

double
DepthPrior::residual (const Superquadric &model, double point_count, Superquadric::ParameterVector *gradient) const
{
  if (gradient)
    gradient->setZero ();
  if (!active_ || !(point_count > 0.0))
    return 0.0;
  const Eigen::Vector3d u = model.getRotation ().transpose () * direction_;
  const Eigen::Vector3d size = model.getSize ();
  const Eigen::Vector3d scaled = u.cwiseProduct (size);
  const double half_depth = scaled.norm ();
  if (!(half_depth > cap_))
    return 0.0;
  const double factor = std::sqrt (weight_ * point_count);
  if (gradient)
  {
    // d h / d a_k = a_k u_k^2 / h; with R -> R exp ([w]x), u -> u + u x w, so d h / d w = (A^2 u) x u / h.
    const Eigen::Vector3d a2u = scaled.cwiseProduct (size);
    gradient->head<3> () = factor * scaled.cwiseProduct (u) / half_depth;
    gradient->tail<3> () = factor * a2u.cross (u) / half_depth;
  }
  return factor * (half_depth - cap_);
}

} // namespace superquadric
} // namespace pcl
