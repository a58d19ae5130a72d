/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Private to pcl_superquadric_visualization (not installed): the surface grid of a part and the camera basis,
 * shared by SceneRenderer's framing and its VTK pipeline.
 */
#pragma once

#include <pcl/superquadric/visualization/scene_renderer.h>

#include <Eigen/Core>

#include <array>
#include <vector>

namespace pcl
{
namespace superquadric
{
namespace visualization
{
namespace detail
{
constexpr double kPi = 3.14159265358979323846;

// tessellation.cpp
void
tessellate (const Superquadric &sq, int n_eta, int n_omega, std::vector<Eigen::Vector3d> &points,
            std::vector<Eigen::Vector3d> *normals);

std::array<Eigen::Vector3d, 4>
planeCorners (const Superquadric &model);

// camera_framing.cpp
bool
cameraBasis (const Camera &camera, Eigen::Vector3d &d, Eigen::Vector3d &u, Eigen::Vector3d &r);

} // namespace detail
} // namespace visualization
} // namespace superquadric
} // namespace pcl
