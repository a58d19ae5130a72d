/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Selection of recover-and-select: greedy selection of descriptions by minimum description length, and dropping
 * redundant ones.
 */
#include "recover_and_select_detail.h"

#include <algorithm>
#include <limits>
#include <queue>

namespace pcl
{
namespace superquadric
{
namespace detail
{
/** Greedy selection by minimum description length: repeatedly take the description that adds the most value
  * for the points not yet explained (lazy evaluation: gains only shrink as coverage grows). */
std::vector<std::size_t>
selectDescriptions (const std::vector<Description> &descs, std::size_t grid_size, double tau,
                    const RecoverAndSelectParameters &p)
{
  std::vector<std::uint8_t> covered (grid_size, 0);
  auto gain = [&] (std::size_t i) {
    const Description &d = descs[i];
    double g = -p.parameter_weight * static_cast<double> (d.model->parameterCount ());
    for (std::size_t k = 0; k < d.region.size (); ++k)
      if (!covered[d.region[k]])
        g += p.point_weight - p.error_weight * d.sqr_distance[k] / (tau * tau);
    return g;
  };
  using Entry = std::pair<double, std::size_t>; // gain, index (smaller index wins ties)
  auto less = [] (const Entry &a, const Entry &b) { return a.first != b.first ? a.first < b.first : a.second > b.second; };
  std::priority_queue<Entry, std::vector<Entry>, decltype (less)> queue (less);
  for (std::size_t i = 0; i < descs.size (); ++i)
    if (descs[i].model)
      queue.emplace (gain (i), i);
  std::vector<std::size_t> selected;
  while (!queue.empty ())
  {
    const Entry top = queue.top ();
    queue.pop ();
    if (top.first <= 0.0)
      break;
    const double g = gain (top.second);
    if (!queue.empty () && less (Entry (g, top.second), queue.top ()))
    {
      queue.emplace (g, top.second);
      continue;
    }
    if (g <= 0.0)
      continue;
    selected.push_back (top.second);
    for (int idx : descs[top.second].region)
      covered[idx] = 1;
  }
  std::sort (selected.begin (), selected.end ());
  return selected;
}

/** Drops selected descriptions whose points are mostly explained by the others as well (a face plane inside the
  * superquadric of its box): among those with less than \a min_fraction of their points their own, repeatedly the
  * one whose own points are worth least (minimum description length: own points less the parameters' cost).
  * Otherwise the final assignment would split their common points between two models by noise. */
void
dropRedundant (std::vector<Description> &descs, std::size_t grid_size, const RecoverAndSelectParameters &p)
{
  if (!(p.min_exclusive_fraction > 0.0))
    return;
  std::vector<std::uint16_t> multiplicity (grid_size, 0);
  for (const Description &d : descs)
    for (int idx : d.region)
      if (multiplicity[idx] < 65535)
        ++multiplicity[idx];
  while (descs.size () > 1)
  {
    double worst = std::numeric_limits<double>::infinity ();
    std::size_t drop = descs.size ();
    for (std::size_t i = 0; i < descs.size (); ++i)
    {
      std::size_t own = 0;
      for (int idx : descs[i].region)
        own += multiplicity[idx] == 1;
      if (static_cast<double> (own) >= p.min_exclusive_fraction * static_cast<double> (descs[i].region.size ()))
        continue;
      const double worth = p.point_weight * static_cast<double> (own) -
                           p.parameter_weight * static_cast<double> (descs[i].model->parameterCount ());
      if (worth < worst)
      {
        worst = worth;
        drop = i;
      }
    }
    if (drop == descs.size ())
      return;
    for (int idx : descs[drop].region)
      --multiplicity[idx];
    descs.erase (descs.begin () + static_cast<std::ptrdiff_t> (drop));
  }
}

} // namespace detail
} // namespace superquadric
} // namespace pcl
