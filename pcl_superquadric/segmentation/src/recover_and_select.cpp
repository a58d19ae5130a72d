/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/segmentation/recover_and_select.h>
#include <pcl/superquadric/segmentation/depth_quantisation.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <cstdlib>

#include <Eigen/Eigenvalues>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pcl
{
namespace superquadric
{
namespace
{
/** The number of OpenMP threads a parallel region may use (1 without OpenMP). */
int
maxThreads ()
{
#ifdef _OPENMP
  return std::max (1, omp_get_max_threads ());
#else
  return 1;
#endif
}

/** A description: a region of the image and the model that explains it. */
struct Description
{
  std::shared_ptr<const PartModel> model;
  std::size_t family {0};
  std::vector<int> region;        // sorted grid indices
  std::vector<float> sqr_distance; // per region point
  double rms {0.0};
  bool growing {true};
  bool switch_tried {false};
  std::uint64_t id {0}; // kept while it grows or switches family; a merge makes a new description
};

/** Per-thread scratch: a stamp per grid point marks membership without clearing. */
struct Scratch
{
  std::vector<std::uint32_t> stamp;
  std::uint32_t current {0};

  void
  next (std::size_t size)
  {
    if (stamp.size () != size)
      stamp.assign (size, 0);
    if (++current == 0)
    {
      std::fill (stamp.begin (), stamp.end (), 0);
      current = 1;
    }
  }
};

/** Which selected description explains each point best (smallest distance among those whose region holds it).
  * After the first selection a description grows only into points it explains at least as well as their current
  * best description: it competes for points instead of re-explaining a neighbour's (a box's superquadric creeping
  * over the table plane next to it). */
struct Claims
{
  std::vector<float> best_sqr_distance;
  std::vector<int> owner; // -1: no description holds the point

  void
  compute (const std::vector<Description> &descs, std::size_t grid_size)
  {
    best_sqr_distance.assign (grid_size, std::numeric_limits<float>::infinity ());
    owner.assign (grid_size, -1);
    size.resize (descs.size ());
    parameters.resize (descs.size ());
    for (std::size_t i = 0; i < descs.size (); ++i)
    {
      size[i] = descs[i].region.size ();
      parameters[i] = descs[i].model->parameterCount ();
    }
    for (std::size_t i = 0; i < descs.size (); ++i)
      for (std::size_t k = 0; k < descs[i].region.size (); ++k)
      {
        const int idx = descs[i].region[k];
        if (descs[i].sqr_distance[k] < best_sqr_distance[idx])
        {
          best_sqr_distance[idx] = descs[i].sqr_distance[k];
          owner[idx] = static_cast<int> (i);
        }
      }
  }

  std::vector<std::size_t> size, parameters; // per description

  /** Whether description \a self may take point \a idx at squared distance \a sqr_distance: when it explains the
    * point at least as well as its owner, or when the owner is of a family with fewer parameters and at most twice
    * as large (a face plane of the box that \a self describes: the richer model may cover it; see mergeable()). */
  bool
  allows (int idx, int self, double sqr_distance) const
  {
    if (owner.empty () || owner[idx] < 0 || owner[idx] == self || sqr_distance <= best_sqr_distance[idx])
      return true;
    const auto o = static_cast<std::size_t> (owner[idx]), me = static_cast<std::size_t> (self);
    return !(parameters[o] < parameters[me] && size[o] > 2 * size[me]);
  }
};

Eigen::Matrix3Xd
gather (const OrganizedPoints &grid, const std::vector<int> &indices, int limit)
{
  const std::size_t n = indices.size ();
  const std::size_t count = limit > 0 ? std::min<std::size_t> (n, static_cast<std::size_t> (limit)) : n;
  Eigen::Matrix3Xd m (3, count);
  const double stride = static_cast<double> (n) / static_cast<double> (count);
  for (std::size_t i = 0; i < count; ++i)
    m.col (i) = grid.points[indices[static_cast<std::size_t> (i * stride)]];
  return m;
}

/** Keeps the points of \a candidates within tau of the model; returns their squared distances. */
void
inliersOf (const OrganizedPoints &grid, const PartModel &model, const std::vector<int> &candidates, double tau,
           std::vector<int> &region, std::vector<float> &sqr_distance)
{
  region.clear ();
  sqr_distance.clear ();
  for (int idx : candidates)
  {
    const double d = model.distance (grid.points[idx]);
    if (d < tau)
    {
      region.push_back (idx);
      sqr_distance.push_back (static_cast<float> (d * d));
    }
  }
}

/** MDL value of explaining the region's points with a model of \a parameters parameters. */
double
descriptionValue (const std::vector<float> &sqr_distance, std::size_t parameters, double tau,
                  const RecoverAndSelectParameters &p)
{
  double error = 0.0;
  for (float d2 : sqr_distance)
    error += d2;
  return p.point_weight * sqr_distance.size () - p.error_weight * error / (tau * tau) -
         p.parameter_weight * static_cast<double> (parameters);
}

/** The most a description of \a count points by a model of \a family can be worth: every point at no error. */
double
upperValue (std::size_t count, const PartModelFamily &family, const RecoverAndSelectParameters &p)
{
  return p.point_weight * static_cast<double> (count) -
         p.parameter_weight * static_cast<double> (family.parameterCount ());
}

double
rmsOf (const std::vector<float> &sqr_distance)
{
  if (sqr_distance.empty ())
    return 0.0;
  double s = 0.0;
  for (float d2 : sqr_distance)
    s += d2;
  return std::sqrt (s / sqr_distance.size ());
}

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

/** Fits family \a f to the candidate points; the description of its inliers. */
Description
refit (const OrganizedPoints &grid, const PartModelFamily &family, std::size_t f, const PartModel *warm,
       const std::vector<int> &candidates, double tau, const RecoverAndSelectParameters &p, double &value)
{
  Description trial;
  value = -std::numeric_limits<double>::infinity ();
  const Eigen::Matrix3Xd sample = gather (grid, candidates, p.fit_subsample);
  if (static_cast<std::size_t> (sample.cols ()) < family.minimumPoints ())
    return trial;
  std::shared_ptr<const PartModel> model = family.fit (sample, warm);
  if (!model)
    return trial;
  trial.model = model;
  trial.family = f;
  inliersOf (grid, *model, candidates, tau, trial.region, trial.sqr_distance);
  trial.rms = rmsOf (trial.sqr_distance);
  value = descriptionValue (trial.sqr_distance, model->parameterCount (), tau, p);
  return trial;
}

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

/** A seed on a curved surface: every family is fitted to its window widened by seed_refit_margin pixels a side
  * (the points connected to the window's centre without a depth jump), and the most compact description that
  * keeps the RMS bar and at least a window's worth of points replaces the seed. */
void
refitCurvedSeed (Description &d, const OrganizedPoints &grid,
                 const std::vector<std::shared_ptr<const PartModelFamily>> &families, double tau, double max_rms,
                 double max_step, const RecoverAndSelectParameters &p)
{
  const int grow = p.seed_refit_margin;
  const int first = d.region.front ();
  const int u0 = first % grid.width - grow, v0 = first / grid.width - grow;
  const int side = p.seed_window + 2 * grow;
  const int centre = d.region[d.region.size () / 2];
  std::vector<int> window; // row-major order: sorted
  for (int dv = 0; dv < side; ++dv)
    for (int du = 0; du < side; ++du)
    {
      const int u = u0 + du, v = v0 + dv;
      if (u < 0 || v < 0 || u >= grid.width || v >= grid.height)
        continue;
      const int j = v * grid.width + u;
      const int ring = std::max (std::abs (u - centre % grid.width), std::abs (v - centre / grid.width));
      if (grid.valid[j] && (grid.points[j] - grid.points[centre]).norm () <= max_step * std::max (1, ring))
        window.push_back (j);
    }
  double best_value = -std::numeric_limits<double>::infinity ();
  Description best;
  for (std::size_t f = 0; f < families.size (); ++f)
  {
    // No fit of this family can be worth more than all the window's points at no error (it would not be kept).
    if (upperValue (window.size (), *families[f], p) <= best_value)
      continue;
    double value = 0.0;
    Description trial = refit (grid, *families[f], f, nullptr, window, tau, p, value);
    if (trial.model && trial.rms <= max_rms && value > best_value &&
        static_cast<int> (trial.region.size ()) >= p.seed_window * p.seed_window)
    {
      best_value = value;
      best = std::move (trial);
    }
  }
  if (best.model)
  {
    best.growing = true;
    best.switch_tried = best.family != 0;
    d = std::move (best);
  }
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

/** Merge trials already made and rejected, kept across selection rounds, and the ids of new (merged)
  * descriptions. A pair is tried again only when one of the two has changed family or grown by more than
  * merge_retry_growth since its rejection. */
struct MergeMemory
{
  struct Rejection
  {
    std::size_t size_a, size_b;
    std::size_t family_a, family_b;
  };
  std::map<std::pair<std::uint64_t, std::uint64_t>, Rejection> rejected; // by (smaller id, larger id)
  std::uint64_t next_id {1};

  /** The pair with the smaller id first. */
  static std::pair<const Description *, const Description *>
  ordered (const Description &a, const Description &b)
  {
    return a.id > b.id ? std::make_pair (&b, &a) : std::make_pair (&a, &b);
  }

  bool
  wasRejected (const Description &a, const Description &b, double retry_growth) const
  {
    const auto [lo, hi] = ordered (a, b);
    const auto it = rejected.find (std::make_pair (lo->id, hi->id));
    if (it == rejected.end ())
      return false;
    const Rejection &r = it->second;
    const auto grew = [retry_growth] (std::size_t now, std::size_t then) {
      return static_cast<double> (now) > (1.0 + retry_growth) * static_cast<double> (then);
    };
    return lo->family == r.family_a && hi->family == r.family_b && !grew (lo->region.size (), r.size_a) &&
           !grew (hi->region.size (), r.size_b);
  }

  /** Accepted trials made past the first accepted one, by the pair's models (valid while both are unchanged:
    * a description that grew has a new model; the models are kept alive so that their addresses stay unique). */
  std::map<std::pair<const PartModel *, const PartModel *>, Description> accepted;
  std::vector<std::shared_ptr<const PartModel>> keep_alive;

  void
  keepAccepted (const Description &a, const Description &b, Description &&merged)
  {
    keep_alive.push_back (a.model);
    keep_alive.push_back (b.model);
    accepted[std::make_pair (a.model.get (), b.model.get ())] = std::move (merged);
  }

  bool
  takeAccepted (const Description &a, const Description &b, Description &merged)
  {
    const auto it = accepted.find (std::make_pair (a.model.get (), b.model.get ()));
    if (it == accepted.end ())
      return false;
    merged = std::move (it->second);
    accepted.erase (it);
    return true;
  }

  void
  reject (const Description &a, const Description &b)
  {
    const auto [lo, hi] = ordered (a, b);
    rejected[std::make_pair (lo->id, hi->id)] =
        Rejection {lo->region.size (), hi->region.size (), lo->family, hi->family};
  }
};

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

/** Noise of the range image: the RMS residual of quadric height fields z = f(x, y) (in each window's principal
  * frame, so that curvature is not counted as noise) fitted to (2r+1)^2 windows of valid points without depth
  * jumps, every \a step pixels; returns the residuals, sorted. */
std::vector<double>
windowNoise (const OrganizedPoints &grid, int radius, int step, double max_step)
{
  std::vector<std::pair<int, int>> origins;
  for (int v = radius; v + radius < grid.height; v += step)
    for (int u = radius; u + radius < grid.width; u += step)
      origins.emplace_back (u, v);
  std::vector<double> residual (origins.size (), -1.0);
#pragma omp parallel for schedule(static)
  for (std::size_t w = 0; w < origins.size (); ++w)
  {
    const int u0 = origins[w].first, v0 = origins[w].second;
    const int side = 2 * radius + 1;
    Eigen::Matrix3Xd pts (3, side * side);
    int count = 0;
    bool ok = true;
    for (int dv = -radius; dv <= radius && ok; ++dv)
      for (int du = -radius; du <= radius && ok; ++du)
      {
        const int j = (v0 + dv) * grid.width + (u0 + du);
        ok = grid.valid[j] != 0;
        if (ok && du > -radius && (grid.points[j] - grid.points[j - 1]).norm () > max_step)
          ok = false;
        if (ok && dv > -radius && (grid.points[j] - grid.points[j - grid.width]).norm () > max_step)
          ok = false;
        if (ok)
          pts.col (count++) = grid.points[j];
      }
    if (!ok)
      continue;
    const Eigen::Vector3d centre = pts.rowwise ().mean ();
    const Eigen::Matrix3Xd c = pts.colwise () - centre;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig (c * c.transpose ());
    const Eigen::Matrix3Xd local = eig.eigenvectors ().transpose () * c; // row 0: along the normal
    Eigen::MatrixXd a (count, 6);
    for (int i = 0; i < count; ++i)
    {
      const double x = local (2, i), y = local (1, i);
      a.row (i) << 1.0, x, y, x * x, x * y, y * y;
    }
    const Eigen::VectorXd z = local.row (0).transpose ();
    const Eigen::VectorXd coef = a.colPivHouseholderQr ().solve (z);
    residual[w] = std::sqrt ((a * coef - z).squaredNorm () / std::max (1, count - 6));
  }
  residual.erase (std::remove_if (residual.begin (), residual.end (), [] (double r) { return !(r >= 0.0); }),
                  residual.end ());
  std::sort (residual.begin (), residual.end ());
  return residual;
}

/** The median of \a v (reordered), 0 when it is empty. */
double
median (std::vector<double> &v)
{
  if (v.empty ())
    return 0.0;
  std::nth_element (v.begin (), v.begin () + v.size () / 2, v.end ());
  return v[v.size () / 2];
}

/** Median spacing of horizontally neighbouring valid points (every 4th row and column). */
double
neighbourSpacing (const OrganizedPoints &grid)
{
  std::vector<double> gaps;
  for (int v = 0; v < grid.height; v += 4)
    for (int u = 0; u + 1 < grid.width; u += 4)
    {
      const int i = v * grid.width + u;
      if (grid.valid[i] && grid.valid[i + 1])
        gaps.push_back ((grid.points[i] - grid.points[i + 1]).norm ());
    }
  return median (gaps);
}

/** Median residual of the plane fits to the seed windows. */
double
seedResidual (const std::vector<Description> &seeds)
{
  std::vector<double> residuals;
  for (const Description &d : seeds)
    residuals.push_back (d.rms);
  return median (residuals);
}

/** Seed windows of \a window x \a window pixels every \a spacing pixels (from \a offset), all of whose points are
  * valid and not \a blocked, each with a model of \a family fitted to it. */
std::vector<Description>
placeSeeds (const OrganizedPoints &grid, const PartModelFamily &family, int window, int spacing, int offset,
            const std::vector<std::uint8_t> *blocked)
{
  std::vector<std::vector<int>> windows;
  for (int v = offset; v + window <= grid.height; v += spacing)
    for (int u = offset; u + window <= grid.width; u += spacing)
    {
      std::vector<int> w;
      bool ok = true;
      for (int dv = 0; dv < window && ok; ++dv)
        for (int du = 0; du < window && ok; ++du)
        {
          const int idx = (v + dv) * grid.width + (u + du);
          ok = grid.valid[idx] != 0 && !(blocked && (*blocked)[idx]);
          w.push_back (idx);
        }
      if (ok)
        windows.push_back (std::move (w));
    }
  std::vector<Description> descs (windows.size ());
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t s = 0; s < windows.size (); ++s)
  {
    const Eigen::Matrix3Xd pts = gather (grid, windows[s], 0);
    std::shared_ptr<const PartModel> model = family.fit (pts, nullptr);
    if (!model)
      continue;
    descs[s].model = model;
    descs[s].region = windows[s];
    std::vector<float> d2;
    for (int idx : windows[s])
    {
      const double d = model->distance (grid.points[idx]);
      d2.push_back (static_cast<float> (d * d));
    }
    descs[s].sqr_distance = d2;
    descs[s].rms = rmsOf (d2);
  }
  descs.erase (std::remove_if (descs.begin (), descs.end (), [] (const Description &d) { return !d.model; }),
               descs.end ());
  return descs;
}

/** Seeds on curved surfaces: where the first family fits a seed window poorly, the other families are fitted to a
  * larger window around it (points connected without a depth jump) and the most compact description is kept;
  * then seeds that still fit badly (across an edge) are dropped. */
void
refitWeakSeeds (std::vector<Description> &descs, const OrganizedPoints &grid,
                const std::vector<std::shared_ptr<const PartModelFamily>> &families, double tau, double max_rms,
                double max_step, const RecoverAndSelectParameters &p)
{
  if (p.seed_refit_ratio > 0.0 && families.size () > 1)
  {
    std::vector<std::size_t> weak;
    for (std::size_t s = 0; s < descs.size (); ++s)
      if (descs[s].rms > p.seed_refit_ratio * max_rms)
        weak.push_back (s);
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t w = 0; w < weak.size (); ++w)
      refitCurvedSeed (descs[weak[w]], grid, families, tau, max_rms, max_step, p);
  }
  descs.erase (std::remove_if (descs.begin (), descs.end (), [&] (const Description &d) { return d.rms > max_rms; }),
               descs.end ());
}

} // namespace

bool
recoverAndSelect (const OrganizedPoints &input, const std::vector<std::shared_ptr<const PartModelFamily>> &families,
                  const RecoverAndSelectParameters &p, RecoverAndSelectResult &result, std::string &error,
                  const std::function<void (const RecoverAndSelectProgress &)> &progress)
{
  result = RecoverAndSelectResult ();
  const std::size_t n = static_cast<std::size_t> (input.width) * static_cast<std::size_t> (input.height);
  if (input.width <= 0 || input.height <= 0 || input.points.size () != n || input.valid.size () != n)
  {
    error = "the range image is empty or its size does not match width x height";
    return false;
  }
  if (!input.sensor_origin.allFinite () || !input.sensor_axis.allFinite ())
  {
    error = "the sensor pose (origin or axis) is not finite";
    return false;
  }
  if (families.empty () || std::any_of (families.begin (), families.end (), [] (const auto &f) { return !f; }))
  {
    error = "no part model family given";
    return false;
  }
  if (p.seed_spacing < 1 || p.seed_window < 2 || p.stages_per_selection < 1 || p.max_stages < 1 ||
      p.min_region_size < 1 || p.fit_subsample < 16 || !(p.min_growth_fraction >= 0.0) || !(p.threshold_noise_factor > 0.0) ||
      !(p.rms_noise_factor > 0.0) || !(p.seed_refit_ratio >= 0.0) || p.seed_refit_margin < 0 || !(p.distance_threshold >= 0.0) ||
      !(p.max_rms_error >= 0.0) || p.growth_depth < 0 || !(p.point_weight > 0.0) || !(p.error_weight >= 0.0) ||
      !(p.min_exclusive_fraction >= 0.0 && p.min_exclusive_fraction <= 1.0) ||
      !(p.parameter_weight >= 0.0) || p.reseed_passes < 0 || !(p.merge_retry_growth >= 0.0) || !std::isfinite (p.merge_retry_growth))
  {
    error = "invalid segmentation parameters (non-positive window, spacing, stage counts or weights)";
    return false;
  }
  if (!(p.depth_step_noise_factor >= 0.0) || !std::isfinite (p.depth_step_noise_factor))
  {
    error = "invalid segmentation parameters (depth_step_noise_factor must be a non-negative number)";
    return false;
  }
  if (p.smooth_radius < 0 || p.smooth_radius > 50 || !(p.smooth_range_sigma > 0.0) || !std::isfinite (p.smooth_range_sigma))
  {
    error = "invalid segmentation parameters (smooth_radius must be in [0, 50] pixels, smooth_range_sigma a positive "
            "number of depth steps)";
    return false;
  }
  std::size_t valid_count = 0;
  for (std::size_t i = 0; i < n; ++i)
    valid_count += input.valid[i] != 0;
  result.labels.assign (n, 0);
  if (valid_count == 0)
  {
    error = "the range image has no valid (finite) point";
    return false;
  }

  // Quantised depth (a Kinect's disparity steps) is detected on the input; the optional smoothing removes the steps.
  const double max_step = 4.0 * std::max (neighbourSpacing (input), 1e-12); // larger 3-D steps between neighbours are depth jumps
  const DepthQuantisation quantisation = estimateDepthQuantisation (input, max_step);
  result.depth_step = quantisation.step;
  OrganizedPoints smoothed;
  if (p.smooth_radius > 0 && quantisation.quantised)
  {
    smoothed = input;
    result.smoothed_points = smoothQuantisedDepth (smoothed, quantisation.coefficient, p.smooth_radius, p.smooth_range_sigma);
  }
  const OrganizedPoints &grid = result.smoothed_points > 0 ? smoothed : input;
  std::vector<Description> descs = placeSeeds (grid, *families[0], p.seed_window, p.seed_spacing, 0, nullptr);
  if (descs.empty ())
  {
    error = "no seed window of " + std::to_string (p.seed_window) + "x" + std::to_string (p.seed_window) +
            " valid points could be fitted";
    return false;
  }
  const std::vector<double> window_noise = windowNoise (grid, 4, 8, max_step);
  const double sigma = window_noise.empty () ? seedResidual (descs) : window_noise[window_noise.size () / 2];
  result.noise = sigma;
  // With quantised depth the local noise is below the step (and the smoothing lowers it further): the noise is at
  // least a fraction of the step.
  double effective_sigma = sigma;
  if (p.distance_threshold <= 0.0 && p.depth_step_noise_factor > 0.0)
    effective_sigma = std::max (sigma, p.depth_step_noise_factor * result.depth_step);
  result.effective_noise = effective_sigma;
  double tau = p.distance_threshold, max_rms = p.max_rms_error;
  if (tau <= 0.0)
  {
    tau = p.threshold_noise_factor * effective_sigma;
    if (max_rms <= 0.0)
      max_rms = p.rms_noise_factor * effective_sigma;
  }
  if (max_rms <= 0.0)
    max_rms = 0.7 * tau;
  result.distance_threshold = tau;
  result.max_rms_error = max_rms;
  if (!(tau > 0.0) || !std::isfinite (tau))
  {
    error = "cannot estimate a distance threshold (all points coincide?); set it explicitly";
    return false;
  }
  refitWeakSeeds (descs, grid, families, tau, max_rms, max_step, p);
  auto report = [&] (const char *stage, int iteration) {
    if (!progress)
      return;
    RecoverAndSelectProgress r;
    r.stage = stage;
    r.iteration = iteration;
    r.descriptions = descs.size ();
    std::vector<std::uint8_t> seen (n, 0);
    for (const Description &d : descs)
      for (int idx : d.region)
        if (!seen[idx])
        {
          seen[idx] = 1;
          ++r.points_explained;
        }
    progress (r);
  };
  report ("seeds", 0);

  const int depth = p.growth_depth > 0 ? p.growth_depth : p.seed_spacing;
  int stage = 0;
  bool selected_once = false;
  MergeMemory merge_memory;
  for (Description &d : descs)
    d.id = merge_memory.next_id++;
  Claims claims;
  // Growing and selection, interleaved until nothing grows (or the stage budget is spent).
  auto growAndSelect = [&] () {
    while (stage < p.max_stages)
    {
      bool any_growing = false;
      for (int k = 0; k < p.stages_per_selection && stage < p.max_stages; ++k, ++stage)
      {
        std::vector<Scratch> scratch (static_cast<std::size_t> (maxThreads ()));
        if (selected_once)
          claims.compute (descs, n);
#pragma omp parallel for schedule(dynamic, 4)
        for (std::size_t i = 0; i < descs.size (); ++i)
        {
          int t = 0;
#ifdef _OPENMP
          t = omp_get_thread_num ();
#endif
          growDescription (descs[i], grid, families, tau, max_rms, max_step, depth, selected_once, p, scratch[t],
                           selected_once ? &claims : nullptr, static_cast<int> (i));
        }
        any_growing = std::any_of (descs.begin (), descs.end (), [] (const Description &d) { return d.growing; });
        report ("growing", stage + 1);
        if (!any_growing)
          break;
      }
      const std::vector<std::size_t> keep = selectDescriptions (descs, n, tau, p);
      std::vector<Description> survivors;
      survivors.reserve (keep.size ());
      for (std::size_t i : keep)
        survivors.push_back (std::move (descs[i]));
      descs.swap (survivors);
      if (mergeAdjacent (descs, grid, families, tau, max_rms, p, merge_memory) > 0)
        any_growing = true;
      dropRedundant (descs, n, p);
      selected_once = true;
      report ("selection", stage);
      if (!any_growing)
        break;
    }
  };
  growAndSelect ();
  // Re-seeding: where a part's first description covered only some of it (a model fitted to one side of a torso
  // does not reach its other side within tau) and the seeds there lost the selection, nothing explains the rest.
  // New seeds on what is left unexplained (a denser grid) grow, compete and merge like the first ones.
  for (int pass = 0; pass < p.reseed_passes && stage < p.max_stages; ++pass)
  {
    std::vector<std::uint8_t> explained (n, 0);
    for (const Description &d : descs)
      for (int idx : d.region)
        explained[idx] = 1;
    const int spacing = std::max (1, p.seed_spacing / 2);
    std::vector<Description> fresh = placeSeeds (grid, *families[0], p.seed_window, spacing, spacing / 2, &explained);
    refitWeakSeeds (fresh, grid, families, tau, max_rms, max_step, p);
    if (fresh.empty ())
      break;
    for (Description &d : fresh)
    {
      d.id = merge_memory.next_id++;
      descs.push_back (std::move (d));
    }
    report ("reseeding", stage);
    growAndSelect ();
  }
  result.stages = stage;

  // Every point goes to the selected model that explains it best (within tau), or to none.
  claims.compute (descs, n);
  const std::vector<float> &best = claims.best_sqr_distance;
  const std::vector<int> &owner = claims.owner;
  std::vector<std::vector<int>> members (descs.size ());
  for (std::size_t idx = 0; idx < n; ++idx)
    if (owner[idx] >= 0)
      members[owner[idx]].push_back (static_cast<int> (idx));
  for (std::size_t i = 0; i < descs.size (); ++i)
  {
    if (static_cast<int> (members[i].size ()) < p.min_region_size)
      continue;
    RecoveredPart part;
    part.model = descs[i].model;
    part.indices = members[i];
    // Final fit on the points the part was given (its description's region may have reached further along
    // surfaces it does not own, e.g. a strip of the table next to a wall, and its warm-started fits may have kept
    // a shape from its seed). PartModelFamily::refine starts from the part's model, so by the family's own
    // measure it is about as good or better; the segmenter's distance can disagree (the radial distance of a superquadric
    // overstates it near the ends of an elongated part), so it does not judge.
    // The fit knows where the sensor was (the superquadric family's depth prior).
    double s = 0.0;
    if (std::shared_ptr<const PartModel> refitted =
            families[descs[i].family]->refine (gather (grid, members[i], p.fit_subsample), *descs[i].model,
                                                 grid.sensor_origin))
    {
      part.model = refitted;
      for (int idx : members[i])
      {
        const double d = refitted->distance (grid.points[idx]);
        s += d * d;
      }
    }
    else
      for (int idx : members[i])
        s += best[idx];
    part.rms_distance = std::sqrt (s / members[i].size ());
    const auto label = static_cast<std::uint32_t> (result.parts.size () + 1);
    for (int idx : members[i])
      result.labels[idx] = label;
    result.parts.push_back (std::move (part));
  }
  report ("assignment", stage);
  return true;
}

} // namespace superquadric
} // namespace pcl
