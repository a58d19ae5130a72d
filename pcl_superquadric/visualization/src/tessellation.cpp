/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Tessellation of SceneRenderer's parts: the (eta, omega) surface grid of a superquadric, the corners of a plane.
 */
#include "scene_renderer_detail.h"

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
/** Vertices (and normals) of the (eta, omega) grid of a superquadric: (n_eta + 1) rows of n_omega. */
void
tessellate (const Superquadric &sq, int n_eta, int n_omega, std::vector<Eigen::Vector3d> &points,
            std::vector<Eigen::Vector3d> *normals)
{
  points.clear ();
  if (normals)
    normals->clear ();
  points.reserve (static_cast<std::size_t> (n_eta + 1) * n_omega);
  for (int i = 0; i <= n_eta; ++i)
  {
    const double eta = -0.5 * kPi + kPi * i / n_eta;
    for (int j = 0; j < n_omega; ++j)
    {
      const double omega = -kPi + 2.0 * kPi * j / n_omega;
      points.push_back (sq.surfacePoint (eta, omega));
      if (normals)
        normals->push_back (sq.surfaceNormal (eta, omega));
    }
  }
}

/** The four corners of a plane patch (centre +- a1 x +- a2 y), counter-clockwise about the normal. */
std::array<Eigen::Vector3d, 4>
planeCorners (const Superquadric &model)
{
  const Eigen::Vector3d c = model.getTranslation ();
  const Eigen::Vector3d x = model.getRotation ().col (0) * model.getSize ()[0];
  const Eigen::Vector3d y = model.getRotation ().col (1) * model.getSize ()[1];
  return {c - x - y, c + x - y, c + x + y, c - x + y};
}
} // namespace detail
} // namespace visualization
} // namespace superquadric
} // namespace pcl
