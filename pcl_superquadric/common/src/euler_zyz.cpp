/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/common/euler_zyz.h>

#include <cmath>

namespace pcl
{
namespace superquadric
{
Eigen::Matrix3d
rotationFromEulerZYZ (double phi, double theta, double psi)
{
  return (Eigen::AngleAxisd (phi, Eigen::Vector3d::UnitZ ()) *
          Eigen::AngleAxisd (theta, Eigen::Vector3d::UnitY ()) *
          Eigen::AngleAxisd (psi, Eigen::Vector3d::UnitZ ()))
      .toRotationMatrix ();
}

Eigen::Vector3d
eulerZYZFromRotation (const Eigen::Matrix3d &r)
{
  const double sin_theta = std::hypot (r (0, 2), r (1, 2));
  const double theta = std::atan2 (sin_theta, r (2, 2));
  constexpr double kSingular = 1e-9;
  if (sin_theta < kSingular)
  {
    // Only phi + psi (theta = 0) or phi - psi (theta = pi) is determined: put it all in phi.
    if (r (2, 2) > 0.0)
      return {std::atan2 (r (1, 0), r (0, 0)), 0.0, 0.0};
    return {std::atan2 (-r (1, 0), r (1, 1)), M_PI, 0.0};
  }
  return {std::atan2 (r (1, 2), r (0, 2)), theta, std::atan2 (r (2, 1), -r (2, 0))};
}

} // namespace superquadric
} // namespace pcl
