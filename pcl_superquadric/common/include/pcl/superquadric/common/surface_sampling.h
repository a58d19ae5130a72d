/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/common/superquadric.h>

#include <cstdint>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief A point of a superquadric surface with its outward unit normal and parameters. */
struct SurfaceSample
{
  /** \brief The surface point, world coordinates. */
  Eigen::Vector3d point;
  /** \brief Outward unit normal, world coordinates. */
  Eigen::Vector3d normal;
  /** \brief Latitude parameter, in [-pi/2, pi/2]. */
  double eta;
  /** \brief Longitude parameter, in [-pi, pi]. */
  double omega;
};

/** \brief Random points distributed uniformly by surface area, exactly on the surface (F = 1).
  *
  * Cells of a fine (eta, omega) grid are drawn with probability proportional to their area, then a point
  * uniformly inside the cell's parameter rectangle; the result is deterministic for a given seed.
  * \param[in] model the superquadric
  * \param[in] count number of points
  * \param[in] seed random seed
  */
std::vector<SurfaceSample>
sampleSurfaceUniform (const Superquadric &model, std::size_t count, std::uint32_t seed);

/** \brief Deterministic equal-distance sampling: rings of constant eta spaced \a spacing apart along the
  * surface, each ring sampled at equal arc length \a spacing (in the spirit of Pilu & Fisher 1995).
  * \param[in] model the superquadric
  * \param[in] spacing target distance between neighbouring samples (cloud units, > 0)
  * \param[in] max_points safety cap on the number of points returned
  */
std::vector<SurfaceSample>
sampleSurfaceEqualDistance (const Superquadric &model, double spacing, std::size_t max_points = 5000000);

/** \brief Surface area, by summing the cells of a fine parameter grid. */
double
surfaceArea (const Superquadric &model);

} // namespace superquadric
} // namespace pcl
