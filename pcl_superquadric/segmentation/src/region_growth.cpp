/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Growth of recover-and-select: a description grows into compatible neighbouring points and may switch family.
 */
#include "recover_and_select_detail.h"

#include <algorithm>
#include <limits>

namespace pcl
{
namespace superquadric
{
namespace detail
{
namespace
{
/** Neighbouring valid points of a region up to \a depth rings (4-neighbours). With a model, only points within tau
  * of it are passed (and walked through); without, any point whose 3-D step from its neighbour stays below
  * \a max_step (no jump across a depth discontinuity). */
std::vector<int>
neighbourhood (const Description &desc, const OrganizedPoints &grid, const PartModel *model, double tau,
               double max_step, int depth, Scratch &scratch, const Claims *claims = nullptr, int self = -1)
{
  scratch.next (grid.points.size ());
  for (int idx : desc.region)
    scratch.stamp[idx] = scratch.current;
  std::vector<int> frontier = desc.region;
  std::vector<int> added;
  for (int ring = 0; ring < depth && !frontier.empty (); ++ring)
  {
    std::vector<int> next;
    for (int idx : frontier)
    {
      const int u = idx % grid.width, v = idx / grid.width;
      const int nb[4][2] = {{u - 1, v}, {u + 1, v}, {u, v - 1}, {u, v + 1}};
      for (const auto &q : nb)
      {
        if (q[0] < 0 || q[1] < 0 || q[0] >= grid.width || q[1] >= grid.height)
          continue;
        const int j = q[1] * grid.width + q[0];
        if (!grid.valid[j] || scratch.stamp[j] == scratch.current)
          continue;
        bool ok;
        if (model)
        {
          const double d = model->distance (grid.points[j]);
          ok = d < tau && (!claims || claims->allows (j, self, d * d));
        }
        else
          ok = (grid.points[j] - grid.points[idx]).norm () < max_step;
        if (!ok)
          continue;
        scratch.stamp[j] = scratch.current;
        next.push_back (j);
        added.push_back (j);
      }
    }
    frontier.swap (next);
  }
  return added;
}

/** A region and points added to it, as one sorted index list. */
std::vector<int>
joined (const std::vector<int> &region, const std::vector<int> &added)
{
  std::vector<int> all = region;
  all.insert (all.end (), added.begin (), added.end ());
  std::sort (all.begin (), all.end ());
  return all;
}
} // namespace

/** One growing stage of a description: add compatible neighbouring points up to \a depth rings and refit with
  * its family (warm start); keep the result while the error stays below the threshold. When the description
  * stops growing, try once the other families (a plane cannot grow around a cylinder, a superquadric can): each is
  * fitted to the region and its unfiltered neighbourhood, and to the region alone and grown one stage from there;
  * the description switches to the trial that describes more points more compactly. */
void
growDescription (Description &desc, const OrganizedPoints &grid,
                 const std::vector<std::shared_ptr<const PartModelFamily>> &families, double tau, double max_rms,
                 double max_step, int depth, bool may_switch, const RecoverAndSelectParameters &p, Scratch &scratch,
                 const Claims *claims, int self)
{
  if (!desc.growing)
    return;
  std::vector<int> added = neighbourhood (desc, grid, desc.model.get (), tau, max_step, depth, scratch, claims, self);
  if (!added.empty ())
  {
    const std::vector<int> candidates = joined (desc.region, added);
    double value = 0.0;
    Description grown = refit (grid, *families[desc.family], desc.family, desc.model.get (), candidates, tau, p, value);
    if (grown.model && grown.rms <= max_rms && grown.region.size () > desc.region.size ())
    {
      const double gained = static_cast<double> (grown.region.size () - desc.region.size ());
      const bool converged = gained < p.min_growth_fraction * static_cast<double> (desc.region.size ());
      grown.growing = true;
      grown.switch_tried = desc.switch_tried;
      grown.id = desc.id;
      desc = std::move (grown);
      if (!converged)
        return;
    }
  }
  // Stopped with this family.
  desc.growing = false;
  if (!may_switch || desc.switch_tried || families.size () < 2 ||
      static_cast<int> (desc.region.size ()) < p.family_switch_points)
    return;
  desc.switch_tried = true;
  std::vector<int> around = neighbourhood (desc, grid, nullptr, tau, max_step, depth, scratch);
  const std::vector<int> candidates = joined (desc.region, around);
  const double current = descriptionValue (desc.sqr_distance, desc.model->parameterCount (), tau, p);
  double best_value = current;
  Description best;
  for (std::size_t f = 0; f < families.size (); ++f)
  {
    if (f == desc.family || upperValue (candidates.size (), *families[f], p) <= best_value)
      continue;
    double value = 0.0;
    Description trial = refit (grid, *families[f], f, nullptr, candidates, tau, p, value);
    if (trial.model && trial.rms <= max_rms && value > best_value)
    {
      best_value = value;
      best = std::move (trial);
    }
    // The unfiltered neighbourhood reaches across edges onto other parts, where one fit to all of it fails. So the
    // family also fits the region alone and is judged one growing stage ahead: a plane strip on a figurine's
    // torso becomes the superquadric that grows over the rest of it.
    if (upperValue (candidates.size (), *families[f], p) <= best_value)
      continue;
    Description own = refit (grid, *families[f], f, nullptr, desc.region, tau, p, value);
    if (!own.model || own.rms > max_rms)
      continue;
    const std::vector<int> ahead = neighbourhood (own, grid, own.model.get (), tau, max_step, depth, scratch);
    if (ahead.empty ())
      continue;
    Description grown = refit (grid, *families[f], f, own.model.get (), joined (own.region, ahead), tau, p, value);
    if (grown.model && grown.rms <= max_rms && value > best_value)
    {
      best_value = value;
      best = std::move (grown);
    }
  }
  if (best.model)
  {
    best.growing = true;
    best.switch_tried = true;
    best.id = desc.id;
    desc = std::move (best);
  }
}

} // namespace detail
} // namespace superquadric
} // namespace pcl
