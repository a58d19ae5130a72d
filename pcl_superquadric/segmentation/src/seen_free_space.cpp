/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/superquadric/segmentation/seen_free_space.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

namespace pcl
{
namespace superquadric
{
Eigen::Matrix3Xd
seenFreeSpace (const OrganizedPoints &grid, const std::vector<int> &owner, int region, const std::vector<int> &members,
               const SeenFreeSpaceOptions &options)
{
  const std::size_t n = static_cast<std::size_t> (std::max (grid.width, 0)) * static_cast<std::size_t> (std::max (grid.height, 0));
  if (n == 0 || grid.points.size () != n || grid.valid.size () != n || owner.size () != n || options.rings < 1 ||
      options.samples_per_ray < 1 || options.max_points < 1 || !(options.tolerance >= 0.0) ||
      !std::isfinite (options.tolerance) || !grid.sensor_origin.allFinite ())
    return Eigen::Matrix3Xd (3, 0);
  std::vector<int> own;
  own.reserve (members.size ());
  for (const int idx : members)
    if (idx >= 0 && static_cast<std::size_t> (idx) < n && owner[static_cast<std::size_t> (idx)] == region &&
        grid.valid[static_cast<std::size_t> (idx)] && grid.points[static_cast<std::size_t> (idx)].allFinite ())
      own.push_back (idx);
  if (own.size () < 3)
    return Eigen::Matrix3Xd (3, 0);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero ();
  for (const int idx : own)
    centroid += grid.points[static_cast<std::size_t> (idx)];
  centroid /= static_cast<double> (own.size ());
  double spread = 0.0;
  for (const int idx : own)
    spread += (grid.points[static_cast<std::size_t> (idx)] - centroid).squaredNorm ();
  const double depth = 2.0 * std::sqrt (spread / static_cast<double> (own.size ()));

  // (outward pixel, outline pixel) pairs; each outward pixel once, with the first outline pixel that reached it.
  static constexpr std::array<std::array<int, 2>, 4> kDirections {{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
  std::vector<std::pair<int, int>> outward;
  for (const int idx : own)
  {
    const int u = idx % grid.width, v = idx / grid.width;
    for (const auto &d : kDirections)
      for (int step = 1; step <= options.rings; ++step)
      {
        const int uu = u + step * d[0], vv = v + step * d[1];
        if (uu < 0 || vv < 0 || uu >= grid.width || vv >= grid.height)
          break;
        const int q = vv * grid.width + uu;
        if (owner[static_cast<std::size_t> (q)] == region || !grid.valid[static_cast<std::size_t> (q)] ||
            !grid.points[static_cast<std::size_t> (q)].allFinite ())
          break;
        outward.emplace_back (q, idx);
      }
  }
  std::stable_sort (outward.begin (), outward.end (),
                    [] (const std::pair<int, int> &a, const std::pair<int, int> &b) { return a.first < b.first; });
  outward.erase (std::unique (outward.begin (), outward.end (),
                              [] (const std::pair<int, int> &a, const std::pair<int, int> &b) { return a.first == b.first; }),
                 outward.end ());

  std::vector<Eigen::Vector3d> samples;
  for (const auto &pair : outward)
  {
    const Eigen::Vector3d ray = grid.points[static_cast<std::size_t> (pair.first)] - grid.sensor_origin;
    const double observed = ray.norm ();
    if (!(observed > 0.0))
      continue;
    const double edge = (grid.points[static_cast<std::size_t> (pair.second)] - grid.sensor_origin).norm ();
    const double near = std::max (0.0, edge - depth);
    const double far = std::min (observed, edge + depth) - options.tolerance;
    if (!(far > near))
      continue;
    const Eigen::Vector3d direction = ray / observed;
    for (int k = 0; k < options.samples_per_ray; ++k)
    {
      const double t = options.samples_per_ray == 1 ? 1.0 : static_cast<double> (k) / (options.samples_per_ray - 1);
      samples.push_back (grid.sensor_origin + (near + t * (far - near)) * direction);
    }
  }
  const std::size_t count = std::min (samples.size (), static_cast<std::size_t> (options.max_points));
  Eigen::Matrix3Xd out (3, static_cast<Eigen::Index> (count));
  for (std::size_t i = 0; i < count; ++i)
    out.col (static_cast<Eigen::Index> (i)) = samples[i * samples.size () / count];
  return out;
}

} // namespace superquadric
} // namespace pcl
