/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pcl
{
namespace superquadric
{
/** \brief Rotation matrix R = Rz(phi) * Ry(theta) * Rz(psi), the ZYZ convention of Krivic & Solina (2004).
  * \param[in] phi first rotation, about z
  * \param[in] theta second rotation, about the new y
  * \param[in] psi third rotation, about the new z
  */
Eigen::Matrix3d
rotationFromEulerZYZ (double phi, double theta, double psi);

/** \brief Rotation matrix from ZYZ angles stored as (phi, theta, psi). */
inline Eigen::Matrix3d
rotationFromEulerZYZ (const Eigen::Vector3d &angles)
{
  return rotationFromEulerZYZ (angles[0], angles[1], angles[2]);
}

/** \brief ZYZ angles (phi, theta, psi) of a rotation matrix, with theta in [0, pi] and phi, psi in (-pi, pi].
  *
  * At the singularities (theta = 0 or pi) psi is set to 0 and phi carries the whole rotation about z.
  * \param[in] rotation a proper rotation matrix
  */
Eigen::Vector3d
eulerZYZFromRotation (const Eigen::Matrix3d &rotation);

} // namespace superquadric
} // namespace pcl
