/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Seeding of recover-and-select: seed windows fitted with the first family, and weak seeds on curved surfaces
 * refitted with the others.
 */
#include "recover_and_select_detail.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace pcl
{
namespace superquadric
{
namespace detail
{
namespace
{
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
} // namespace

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

} // namespace detail
} // namespace superquadric
} // namespace pcl
