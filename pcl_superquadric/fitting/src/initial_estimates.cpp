/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Initial estimates and restarts of SuperquadricFitter: principal-axis and one-sided starting superquadrics,
 * bounding a start, scoring a restart.
 */
#include "fitting_detail.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace pcl
{
namespace superquadric
{
namespace detail
{
/** RMS distance by which restarts are compared: the approximate Euclidean distance when that is the cost (the
  * radial one overstates the distance near the ends of elongated parts, and so favours bloated superquadrics),
  * else the radial distance (the Solina-Bajcsy cost favours small superquadrics). */
double
restartScore (const Eigen::Matrix3Xd &points, const Superquadric &model, FitCost cost, const ViewPriors &prior)
{
  double rms = 0.0;
  if (cost != FitCost::APPROXIMATE_DISTANCE)
    rms = weightedRmsDistance (points, nullptr, model);
  else
  {
    std::vector<double> distance (points.cols ());
    for (Eigen::Index i = 0; i < points.cols (); ++i)
      distance[i] = model.approximateDistance (points.col (i));
    rms = weightedRms (distance, nullptr);
  }
  if (!prior.active ())
    return rms;
  // The priors' cost per point, in the same squared units: the score stays an RMS.
  const double count = static_cast<double> (points.cols ());
  const double r = prior.depth.residual (model, count);
  return std::sqrt (rms * rms + r * r / count);
}

/** A normalised starting superquadric brought inside the fit's bounds (exponents, and sizes relative to the
  * points' RMS radius of 1). */
Superquadric
withinBounds (Superquadric model, const FitOptions &options)
{
  model.setShape (std::clamp (model.getEpsilon1 (), options.min_epsilon, options.max_epsilon),
                  std::clamp (model.getEpsilon2 (), options.min_epsilon, options.max_epsilon));
  model.setSize (model.getSize ().cwiseMax (options.min_size_fraction).cwiseMin (options.max_size_factor));
  return model;
}

} // namespace detail

Superquadric
SuperquadricFitter::initialEstimate (const Eigen::Matrix3Xd &points, int z_axis)
{
  const Eigen::Vector3d centroid = points.rowwise ().mean ();
  const Eigen::Matrix3Xd centred = points.colwise () - centroid;
  const Eigen::Matrix3d scatter = centred * centred.transpose () / std::max<double> (1.0, points.cols ());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig (scatter);
  Eigen::Matrix3d axes = eig.eigenvectors (); // columns sorted by increasing eigenvalue
  // Local z along the chosen principal axis; x, y along the other two, right-handed.
  const int zi = std::clamp (z_axis, 0, 2);
  const int xi = (zi + 1) % 3;
  const int yi = (zi + 2) % 3;
  Eigen::Matrix3d rotation;
  rotation.col (0) = axes.col (xi);
  rotation.col (1) = axes.col (yi);
  rotation.col (2) = rotation.col (0).cross (rotation.col (1));
  // Half extents and mid-range along the axes.
  const Eigen::Matrix3Xd local = rotation.transpose () * centred;
  const Eigen::Vector3d lo = local.rowwise ().minCoeff ();
  const Eigen::Vector3d hi = local.rowwise ().maxCoeff ();
  Eigen::Vector3d size = 0.5 * (hi - lo);
  const double floor = std::max (1e-12, 1e-3 * size.maxCoeff ());
  size = size.cwiseMax (floor);
  const Eigen::Vector3d centre = centroid + rotation * (0.5 * (hi + lo));
  return Superquadric (size, 1.0, 1.0, centre, rotation);
}

Superquadric
SuperquadricFitter::oneSidedEstimate (const Eigen::Matrix3Xd &points, int z_axis, bool depth_from_curvature)
{
  Superquadric estimate = initialEstimate (points, z_axis);
  if (points.cols () < 6)
    return estimate;
  const Eigen::Vector3d centroid = points.rowwise ().mean ();
  const Eigen::Matrix3Xd centred = points.colwise () - centroid;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig (centred * centred.transpose ());
  const Eigen::Vector3d normal = eig.eigenvectors ().col (0); // smallest spread: the line of sight, roughly
  const Eigen::VectorXd h = normal.transpose () * centred;
  const Eigen::VectorXd u = eig.eigenvectors ().col (1).transpose () * centred;
  const Eigen::VectorXd w = eig.eigenvectors ().col (2).transpose () * centred;
  // Height field h = c0 + k_u u^2 + k_w w^2: the solid lies on the side the surface's rim bends to.
  Eigen::MatrixXd design (points.cols (), 3);
  design.col (0).setOnes ();
  design.col (1) = u.array ().square ().matrix ();
  design.col (2) = w.array ().square ().matrix ();
  const Eigen::Vector3d k = design.colPivHouseholderQr ().solve (h);
  if (!k.allFinite () || k[1] + k[2] == 0.0)
    return estimate;
  const double side = k[1] + k[2] > 0.0 ? 1.0 : -1.0;
  const double half_u = 0.5 * (u.maxCoeff () - u.minCoeff ());
  const double half_h = 0.5 * (h.maxCoeff () - h.minCoeff ());
  double depth = half_u;
  if (depth_from_curvature)
  {
    const double radius = std::abs (k[1]) > 0.0 ? 0.5 / std::abs (k[1]) : 3.0 * half_u;
    depth = std::clamp (radius, std::max (half_h, 0.3 * half_u), 3.0 * half_u);
  }
  // The local axis closest to the line of sight takes the depth.
  const Eigen::Matrix3d rotation = estimate.getRotation ();
  Eigen::Index axis = 0;
  (rotation.transpose () * normal).cwiseAbs ().maxCoeff (&axis);
  Eigen::Vector3d size = estimate.getSize ();
  size[axis] = std::max (size[axis], depth);
  estimate.setSize (size);
  // The front of the surface (its extreme on the side away from the solid) is the solid's pole.
  const double front = side > 0.0 ? h.minCoeff () : h.maxCoeff ();
  const Eigen::Vector3d translation = estimate.getTranslation ();
  const double current = normal.dot (translation - centroid);
  estimate.setTranslation (translation + normal * (front + side * size[axis] - current));
  return estimate;
}

} // namespace superquadric
} // namespace pcl
