/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Merging of recover-and-select: adjacent selected descriptions replaced by one model of their union.
 */
#include "recover_and_select_detail.h"

#include <algorithm>
#include <iterator>

namespace pcl
{
namespace superquadric
{
namespace detail
{
namespace
{
/** Whether two adjacent descriptions are worth a merge trial: the same family, or different families where the
  * description of the family with fewer parameters is at most twice as large as the other (a box face next to
  * the box's superquadric, not the table under an object). */
bool
mergeable (const Description &a, const Description &b)
{
  if (a.family == b.family)
    return true;
  const Description &poor = a.model->parameterCount () < b.model->parameterCount () ? a : b;
  const Description &rich = &poor == &a ? b : a;
  return poor.region.size () <= 2 * rich.region.size ();
}

/** The merge trial of two adjacent descriptions: one model of the richer family (or, for the same family, warm
  * started from the larger) fitted to their union; returned (with a model) when it explains the union at least as
  * compactly as the two do together (each point by the closer model, at the cost of both models' parameters) and
  * keeps the RMS bar, else returned without a model. */
Description
tryMerge (const Description &a, const Description &b, const OrganizedPoints &grid,
          const std::vector<std::shared_ptr<const PartModelFamily>> &families, double tau, double max_rms,
          const RecoverAndSelectParameters &p)
{
  std::vector<int> candidates;
  std::set_union (a.region.begin (), a.region.end (), b.region.begin (), b.region.end (),
                  std::back_inserter (candidates));
  // The two descriptions together explain the union (each point by the closer model).
  std::vector<float> both;
  both.reserve (candidates.size ());
  std::size_t ia = 0, ib = 0;
  while (ia < a.region.size () || ib < b.region.size ())
  {
    if (ib >= b.region.size () || (ia < a.region.size () && a.region[ia] < b.region[ib]))
      both.push_back (a.sqr_distance[ia++]);
    else if (ia >= a.region.size () || b.region[ib] < a.region[ia])
      both.push_back (b.sqr_distance[ib++]);
    else
      both.push_back (std::min (a.sqr_distance[ia++], b.sqr_distance[ib++]));
  }
  const bool one_family = a.family == b.family;
  const std::size_t parameters = a.model->parameterCount () + b.model->parameterCount ();
  // Same family: warm start from the larger; across families: the richer family, from its own model.
  const Description *base = one_family ? (a.region.size () >= b.region.size () ? &a : &b)
                                       : (a.model->parameterCount () >= b.model->parameterCount () ? &a : &b);
  double value = 0.0;
  Description merged =
      refit (grid, *families[base->family], base->family, base->model.get (), candidates, tau, p, value);
  if (!one_family)
  {
    // A model grown on one face is a poor start for the whole object: a fresh fit as well, the better kept.
    double cold_value = 0.0;
    Description cold = refit (grid, *families[base->family], base->family, nullptr, candidates, tau, p, cold_value);
    if (cold.model && (!merged.model || cold_value > value))
    {
      merged = std::move (cold);
      value = cold_value;
    }
  }
  const double separate = descriptionValue (both, parameters, tau, p);
  if (!(merged.model && merged.rms <= max_rms && value >= separate))
    return Description ();
  merged.growing = true;
  merged.switch_tried = a.switch_tried && b.switch_tried;
  return merged;
}
} // namespace

/** Merges adjacent selected descriptions when one model explains their union at least as compactly (two planes
  * that grew on the same table, two superquadrics on one part, a box face and the box). Pairs are taken in a
  * deterministic order, largest first, and the first accepted merge is applied before the next is chosen (one at a
  * time: a box's superquadric so takes its face tiles one by one, before they make one large face plane). The
  * adjacency is computed once and updated by each merge (the merged description is adjacent to both parts'
  * neighbours). The trials are evaluated a few at a time in parallel, in order; the outcome is that of trying them
  * one by one. Returns the number of merges. */
int
mergeAdjacent (std::vector<Description> &descs, const OrganizedPoints &grid,
               const std::vector<std::shared_ptr<const PartModelFamily>> &families, double tau, double max_rms,
               const RecoverAndSelectParameters &p, MergeMemory &memory)
{
  const std::size_t n = grid.points.size ();
  std::vector<int> owner (n, -1);
  for (std::size_t i = 0; i < descs.size (); ++i)
    for (int idx : descs[i].region)
      if (owner[idx] < 0)
        owner[idx] = static_cast<int> (i);
  std::vector<std::pair<int, int>> adjacent;
  for (int v = 0; v < grid.height; ++v)
    for (int u = 0; u < grid.width; ++u)
    {
      const int a = owner[v * grid.width + u];
      if (a < 0)
        continue;
      const int right = u + 1 < grid.width ? owner[v * grid.width + u + 1] : -1;
      const int down = v + 1 < grid.height ? owner[(v + 1) * grid.width + u] : -1;
      for (int b : {right, down})
        if (b >= 0 && b != a)
          adjacent.emplace_back (std::min (a, b), std::max (a, b));
    }
  std::sort (adjacent.begin (), adjacent.end ());
  adjacent.erase (std::unique (adjacent.begin (), adjacent.end ()), adjacent.end ());
  std::vector<std::uint8_t> gone (descs.size (), 0);
  int merges = 0;
  for (bool changed = true; changed;)
  {
    changed = false;
    std::vector<std::pair<int, int>> pairs;
    for (const auto &x : adjacent)
      if (mergeable (descs[x.first], descs[x.second]) &&
          !memory.wasRejected (descs[x.first], descs[x.second], p.merge_retry_growth))
        pairs.push_back (x);
    std::sort (pairs.begin (), pairs.end (), [&] (const auto &x, const auto &y) {
      const std::size_t sx = descs[x.first].region.size () + descs[x.second].region.size ();
      const std::size_t sy = descs[y.first].region.size () + descs[y.second].region.size ();
      return sx != sy ? sx > sy : x < y;
    });
    // Trials are made in order, a few at a time in parallel, up to the first accepted one; accepted trials past it
    // are kept for later (valid while both descriptions are unchanged).
    const std::size_t chunk = static_cast<std::size_t> (maxThreads ());
    for (std::size_t begin = 0; begin < pairs.size () && !changed; begin += chunk)
    {
      const std::size_t end = std::min (pairs.size (), begin + chunk);
      std::vector<Description> trials (end - begin);
      std::vector<std::uint8_t> known (end - begin, 0);
      for (std::size_t k = begin; k < end; ++k)
        known[k - begin] = memory.takeAccepted (descs[pairs[k].first], descs[pairs[k].second], trials[k - begin]);
#pragma omp parallel for schedule(dynamic, 1)
      for (std::size_t k = begin; k < end; ++k)
        if (!known[k - begin])
          trials[k - begin] =
              tryMerge (descs[pairs[k].first], descs[pairs[k].second], grid, families, tau, max_rms, p);
      std::size_t first = end;
      for (std::size_t k = begin; k < end; ++k)
      {
        Description &trial = trials[k - begin];
        const Description &a = descs[pairs[k].first], &b = descs[pairs[k].second];
        if (!trial.model)
          memory.reject (a, b);
        else if (first < end)
          memory.keepAccepted (a, b, std::move (trial));
        else
          first = k;
      }
      if (first < end)
      {
        const int keep = pairs[first].first, drop = pairs[first].second;
        Description &merged = trials[first - begin];
        merged.id = memory.next_id++;
        descs[keep] = std::move (merged);
        gone[drop] = 1;
        descs[drop] = Description ();
        for (auto &x : adjacent)
        {
          if (x.first == drop)
            x.first = keep;
          if (x.second == drop)
            x.second = keep;
          x = std::make_pair (std::min (x.first, x.second), std::max (x.first, x.second));
        }
        adjacent.erase (std::remove_if (adjacent.begin (), adjacent.end (),
                                        [] (const auto &x) { return x.first == x.second; }),
                        adjacent.end ());
        std::sort (adjacent.begin (), adjacent.end ());
        adjacent.erase (std::unique (adjacent.begin (), adjacent.end ()), adjacent.end ());
        ++merges;
        changed = true;
      }
    }
  }
  std::size_t out = 0;
  for (std::size_t i = 0; i < descs.size (); ++i)
    if (!gone[i])
    {
      if (out != i)
        descs[out] = std::move (descs[i]);
      ++out;
    }
  descs.resize (out);
  return merges;
}

} // namespace detail
} // namespace superquadric
} // namespace pcl
