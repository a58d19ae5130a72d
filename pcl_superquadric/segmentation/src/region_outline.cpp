/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/superquadric/segmentation/region_outline.h>

#include <array>
#include <cmath>
#include <cstddef>

namespace pcl
{
namespace superquadric
{
namespace
{
enum class Outward
{
  INSIDE, // the neighbour is in the region: not an outline direction
  ENDS,   // the part visibly ends this way
  OPEN,   // it may go on unseen, or nothing decides within reach
};

Outward
classify (const OrganizedPoints &grid, const std::vector<int> &owner, int region, int u, int v, int du, int dv,
          double range, double jump, double tolerance, int reach)
{
  for (int step = 1; step <= reach; ++step)
  {
    const int uu = u + step * du, vv = v + step * dv;
    if (uu < 0 || vv < 0 || uu >= grid.width || vv >= grid.height)
      return Outward::OPEN;
    const std::size_t q = static_cast<std::size_t> (vv) * static_cast<std::size_t> (grid.width) +
                          static_cast<std::size_t> (uu);
    if (owner[q] == region)
      return step == 1 ? Outward::INSIDE : Outward::OPEN;
    if (!grid.valid[q] || !grid.points[q].allFinite ())
      return Outward::OPEN;
    const double other = (grid.points[q] - grid.sensor_origin).norm ();
    if (other > range + jump)
      return Outward::ENDS;
    if (owner[q] >= 0)
      return other >= range - tolerance ? Outward::ENDS : Outward::OPEN;
    if (other < range - jump)
      return Outward::OPEN;
  }
  return Outward::OPEN;
}
} // namespace

PartOutline
regionOutline (const OrganizedPoints &grid, const std::vector<int> &owner, int region,
               const std::vector<int> &members, double jump, double tolerance, int reach)
{
  PartOutline outline;
  const std::size_t n = static_cast<std::size_t> (std::max (grid.width, 0)) * static_cast<std::size_t> (std::max (grid.height, 0));
  if (n == 0 || grid.points.size () != n || grid.valid.size () != n || owner.size () != n || !(jump > 0.0) ||
      !std::isfinite (jump) || !(tolerance >= 0.0) || !(tolerance <= jump) || reach < 1 ||
      !grid.sensor_origin.allFinite ())
    return outline;
  static constexpr std::array<std::array<int, 2>, 4> kDirections {{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
  std::vector<Eigen::Vector3d> points;
  for (const int idx : members)
  {
    if (idx < 0 || static_cast<std::size_t> (idx) >= n || owner[static_cast<std::size_t> (idx)] != region ||
        !grid.valid[static_cast<std::size_t> (idx)] || !grid.points[static_cast<std::size_t> (idx)].allFinite ())
      continue;
    const int u = idx % grid.width, v = idx / grid.width;
    const double range = (grid.points[static_cast<std::size_t> (idx)] - grid.sensor_origin).norm ();
    bool on_outline = false, ends = false;
    for (const auto &d : kDirections)
    {
      const Outward outward = classify (grid, owner, region, u, v, d[0], d[1], range, jump, tolerance, reach);
      on_outline = on_outline || outward != Outward::INSIDE;
      ends = ends || outward == Outward::ENDS;
    }
    if (!on_outline)
      continue;
    points.push_back (grid.points[static_cast<std::size_t> (idx)]);
    outline.ends.push_back (ends ? 1 : 0);
  }
  outline.points.resize (3, static_cast<Eigen::Index> (points.size ()));
  for (std::size_t i = 0; i < points.size (); ++i)
    outline.points.col (static_cast<Eigen::Index> (i)) = points[i];
  return outline;
}

} // namespace superquadric
} // namespace pcl
