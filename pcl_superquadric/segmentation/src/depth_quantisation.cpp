/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/segmentation/depth_quantisation.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace pcl
{
namespace superquadric
{
namespace
{
/** The q-quantile (0..1) of \a v by nth_element (reorders v); v must not be empty. */
double
quantile (std::vector<double> &v, double q)
{
  const std::size_t k = std::min (v.size () - 1, static_cast<std::size_t> (q * static_cast<double> (v.size ())));
  std::nth_element (v.begin (), v.begin () + static_cast<std::ptrdiff_t> (k), v.end ());
  return v[k];
}

/** Depth of every valid point along the sensor's axis, (p - origin) . axis, 0 for invalid ones; false (and nothing
  * written) when the image's size does not match or the axis is not a direction. */
bool
sensorDepths (const OrganizedPoints &grid, std::vector<double> &depth)
{
  const std::size_t n = static_cast<std::size_t> (std::max (grid.width, 0)) * static_cast<std::size_t> (std::max (grid.height, 0));
  if (n == 0 || grid.points.size () != n || grid.valid.size () != n)
    return false;
  const double axis_norm = grid.sensor_axis.norm ();
  if (!(axis_norm > 0.0) || !std::isfinite (axis_norm))
    return false;
  const Eigen::Vector3d axis = grid.sensor_axis / axis_norm;
  depth.assign (n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    if (grid.valid[i])
      depth[i] = (grid.points[i] - grid.sensor_origin).dot (axis);
  return true;
}
} // namespace

DepthQuantisation
estimateDepthQuantisation (const OrganizedPoints &grid, double max_step)
{
  DepthQuantisation out;
  std::vector<double> depth;
  if (!sensorDepths (grid, depth))
    return out;
  const std::size_t n = depth.size ();
  const double origin_scale = grid.sensor_origin.cwiseAbs ().maxCoeff ();
  std::vector<double> depths;
  for (std::size_t i = 0; i < n; ++i)
    if (grid.valid[i] && depth[i] > 0.0)
      depths.push_back (depth[i]);
  if (depths.empty ())
    return out;
  out.median_depth = quantile (depths, 0.5);

  std::size_t equal = 0;
  std::vector<double> ratio; // |z1 - z2| / (z1 z2) of the non-zero steps
  // Per pixel, its pair with the right (0) and the lower (1) neighbour: 0 not examined, 1 equal depth, 2 a step.
  std::vector<std::uint8_t> kind[2] = {std::vector<std::uint8_t> (n, 0), std::vector<std::uint8_t> (n, 0)};
  auto pair = [&] (std::size_t i, std::size_t j, int direction) {
    if (!grid.valid[i] || !grid.valid[j] || !(depth[i] > 0.0) || !(depth[j] > 0.0))
      return;
    if ((grid.points[i] - grid.points[j]).norm () > max_step)
      return;
    ++out.pairs;
    kind[direction][i] = 2;
    const double dz = std::abs (depth[i] - depth[j]);
    const double scale = std::max (grid.points[i].cwiseAbs ().maxCoeff (), grid.points[j].cwiseAbs ().maxCoeff ()) +
                         origin_scale + std::max (depth[i], depth[j]);
    if (dz <= 1e-6 * scale)
    {
      ++equal;
      kind[direction][i] = 1;
    }
    else
      ratio.push_back (dz / (depth[i] * depth[j]));
  };
  for (int v = 0; v < grid.height; ++v)
    for (int u = 0; u < grid.width; ++u)
    {
      const std::size_t i = static_cast<std::size_t> (v) * static_cast<std::size_t> (grid.width) + static_cast<std::size_t> (u);
      if (u + 1 < grid.width)
        pair (i, i + 1, 0);
      if (v + 1 < grid.height)
        pair (i, i + static_cast<std::size_t> (grid.width), 1);
    }
  if (out.pairs == 0)
    return out;
  out.equal_fraction = static_cast<double> (equal) / static_cast<double> (out.pairs);
  if (out.equal_fraction < 0.3 || ratio.size () < 20)
    return out;
  // Steps and equal depths alternate on the same surfaces: a step's pair is next to an equal pair along its
  // direction (a noiseless slanted plane has steps only, a fronto-parallel one equal depths only).
  std::size_t steps = 0, mixed = 0;
  for (int v = 0; v < grid.height; ++v)
    for (int u = 0; u < grid.width; ++u)
    {
      const std::size_t i = static_cast<std::size_t> (v) * static_cast<std::size_t> (grid.width) + static_cast<std::size_t> (u);
      const std::size_t w = static_cast<std::size_t> (grid.width);
      if (kind[0][i] == 2)
      {
        ++steps;
        mixed += (u > 0 && kind[0][i - 1] == 1) || (u + 1 < grid.width && kind[0][i + 1] == 1);
      }
      if (kind[1][i] == 2)
      {
        ++steps;
        mixed += (v > 0 && kind[1][i - w] == 1) || (v + 1 < grid.height && kind[1][i + w] == 1);
      }
    }
  if (static_cast<double> (mixed) < 0.3 * static_cast<double> (steps))
    return out;
  const double q20 = quantile (ratio, 0.2);
  std::vector<double> first_step;
  for (double r : ratio)
    if (r <= 1.5 * q20)
      first_step.push_back (r);
  const double c = quantile (first_step, 0.5);
  const double q05 = quantile (ratio, 0.05);
  if (!(c > 0.0) || !std::isfinite (c) || q05 < 0.4 * c)
    return out;
  out.quantised = true;
  out.coefficient = c;
  out.step = c * out.median_depth * out.median_depth;
  return out;
}

std::size_t
smoothQuantisedDepth (OrganizedPoints &grid, double coefficient, int radius, double range_sigma)
{
  std::vector<double> depth;
  if (!(coefficient > 0.0) || !std::isfinite (coefficient) || radius < 1 || !(range_sigma > 0.0) ||
      !std::isfinite (range_sigma) || !sensorDepths (grid, depth))
    return 0;
  const double spatial_sigma = 0.5 * radius;
  std::vector<double> spatial;
  for (int dv = -radius; dv <= radius; ++dv)
    for (int du = -radius; du <= radius; ++du)
      spatial.push_back (std::exp (-(du * du + dv * dv) / (2.0 * spatial_sigma * spatial_sigma)));
  std::vector<Eigen::Vector3d> out = grid.points;
  std::size_t moved = 0;
#pragma omp parallel for schedule(static) reduction(+ : moved)
  for (int v = 0; v < grid.height; ++v)
    for (int u = 0; u < grid.width; ++u)
    {
      const std::size_t i = static_cast<std::size_t> (v) * grid.width + u;
      const double di = depth[i];
      if (!grid.valid[i] || !(di > 0.0))
        continue;
      const double s = range_sigma * coefficient * di * di;
      double sum_w = 0.0, sum_wdd = 0.0; // weighted depth differences: exactly 0 on a terrace of equal depths
      int k = 0;
      for (int dv = -radius; dv <= radius; ++dv)
        for (int du = -radius; du <= radius; ++du, ++k)
        {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= grid.width || vv >= grid.height)
            continue;
          const std::size_t j = static_cast<std::size_t> (vv) * grid.width + uu;
          if (!grid.valid[j] || !(depth[j] > 0.0))
            continue;
          const double dd = (depth[j] - di) / s;
          if (std::abs (dd) > 3.0)
            continue;
          const double w = spatial[k] * std::exp (-0.5 * dd * dd);
          sum_w += w;
          sum_wdd += w * (depth[j] - di);
        }
      const double target = di + sum_wdd / sum_w;
      if (target != di)
      {
        out[i] = grid.sensor_origin + (grid.points[i] - grid.sensor_origin) * (target / di);
        ++moved;
      }
    }
  grid.points.swap (out);
  return moved;
}

} // namespace superquadric
} // namespace pcl
