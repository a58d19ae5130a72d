/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/surface_sampling.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace pcl
{
namespace superquadric
{
namespace
{
constexpr int kEtaCells = 128;
constexpr int kOmegaCells = 256;

double
etaAt (int i)
{
  return -M_PI / 2.0 + M_PI * i / kEtaCells;
}

double
omegaAt (int j)
{
  return -M_PI + 2.0 * M_PI * j / kOmegaCells;
}

/** Areas of the grid cells, row-major over (eta, omega). */
std::vector<double>
cellAreas (const Superquadric &model)
{
  std::vector<Eigen::Vector3d> grid ((kEtaCells + 1) * (kOmegaCells + 1));
  for (int i = 0; i <= kEtaCells; ++i)
    for (int j = 0; j <= kOmegaCells; ++j)
      grid[i * (kOmegaCells + 1) + j] = model.surfacePoint (etaAt (i), omegaAt (j));
  std::vector<double> area (kEtaCells * kOmegaCells);
  for (int i = 0; i < kEtaCells; ++i)
    for (int j = 0; j < kOmegaCells; ++j)
    {
      const Eigen::Vector3d &p00 = grid[i * (kOmegaCells + 1) + j];
      const Eigen::Vector3d &p01 = grid[i * (kOmegaCells + 1) + j + 1];
      const Eigen::Vector3d &p10 = grid[(i + 1) * (kOmegaCells + 1) + j];
      const Eigen::Vector3d &p11 = grid[(i + 1) * (kOmegaCells + 1) + j + 1];
      area[i * kOmegaCells + j] =
          0.5 * ((p10 - p00).cross (p11 - p00).norm () + (p11 - p00).cross (p01 - p00).norm ());
    }
  return area;
}

SurfaceSample
makeSample (const Superquadric &model, double eta, double omega)
{
  return {model.surfacePoint (eta, omega), model.surfaceNormal (eta, omega), eta, omega};
}

} // namespace

double
surfaceArea (const Superquadric &model)
{
  const std::vector<double> area = cellAreas (model);
  double total = 0.0;
  for (double a : area)
    total += a;
  return total;
}

std::vector<SurfaceSample>
sampleSurfaceUniform (const Superquadric &model, std::size_t count, std::uint32_t seed)
{
  std::vector<SurfaceSample> out;
  if (count == 0 || !model.isValid ())
    return out;
  const std::vector<double> area = cellAreas (model);
  std::vector<double> cumulative (area.size ());
  std::partial_sum (area.begin (), area.end (), cumulative.begin ());
  const double total = cumulative.back ();
  if (!(total > 0.0))
    return out;
  std::mt19937 rng (seed);
  std::uniform_real_distribution<double> unit (0.0, 1.0);
  out.reserve (count);
  for (std::size_t k = 0; k < count; ++k)
  {
    const double u = unit (rng) * total;
    const std::size_t cell =
        std::min<std::size_t> (std::lower_bound (cumulative.begin (), cumulative.end (), u) - cumulative.begin (),
                               area.size () - 1);
    const int i = static_cast<int> (cell / kOmegaCells);
    const int j = static_cast<int> (cell % kOmegaCells);
    const double eta = etaAt (i) + unit (rng) * (M_PI / kEtaCells);
    const double omega = omegaAt (j) + unit (rng) * (2.0 * M_PI / kOmegaCells);
    out.push_back (makeSample (model, eta, omega));
  }
  return out;
}

std::vector<SurfaceSample>
sampleSurfaceEqualDistance (const Superquadric &model, double spacing, std::size_t max_points)
{
  std::vector<SurfaceSample> out;
  if (!(spacing > 0.0) || !std::isfinite (spacing) || !model.isValid ())
    return out;
  constexpr int kFine = 2048;
  // Meridian arc length, taking at each step the longest of a few meridians so spacing is never exceeded.
  const double meridians[] = {0.0, M_PI / 4.0, M_PI / 2.0, 3.0 * M_PI / 4.0, M_PI, -M_PI / 2.0, -M_PI / 4.0,
                              -3.0 * M_PI / 4.0};
  std::vector<double> arc (kFine + 1, 0.0);
  for (int i = 1; i <= kFine; ++i)
  {
    const double e0 = -M_PI / 2.0 + M_PI * (i - 1) / kFine;
    const double e1 = -M_PI / 2.0 + M_PI * i / kFine;
    double step = 0.0;
    for (double w : meridians)
      step = std::max (step, (model.surfacePoint (e1, w) - model.surfacePoint (e0, w)).norm ());
    arc[i] = arc[i - 1] + step;
  }
  const int rings = std::max (1, static_cast<int> (std::ceil (arc.back () / spacing)));
  std::vector<double> ring_arc (kFine + 1);
  for (int r = 0; r <= rings && out.size () < max_points; ++r)
  {
    const double target = arc.back () * r / rings;
    const std::size_t idx =
        std::min<std::size_t> (std::lower_bound (arc.begin (), arc.end (), target) - arc.begin (), kFine);
    const double eta = -M_PI / 2.0 + M_PI * static_cast<double> (idx) / kFine;
    if (r == 0 || r == rings)
    {
      out.push_back (makeSample (model, r == 0 ? -M_PI / 2.0 : M_PI / 2.0, 0.0));
      continue;
    }
    ring_arc[0] = 0.0;
    for (int j = 1; j <= kFine; ++j)
      ring_arc[j] = ring_arc[j - 1] + (model.surfacePoint (eta, -M_PI + 2.0 * M_PI * j / kFine) -
                                       model.surfacePoint (eta, -M_PI + 2.0 * M_PI * (j - 1) / kFine))
                                          .norm ();
    const int count = std::max (1, static_cast<int> (std::round (ring_arc.back () / spacing)));
    for (int k = 0; k < count && out.size () < max_points; ++k)
    {
      const double t = ring_arc.back () * k / count;
      const std::size_t j =
          std::min<std::size_t> (std::lower_bound (ring_arc.begin (), ring_arc.end (), t) - ring_arc.begin (), kFine);
      out.push_back (makeSample (model, eta, -M_PI + 2.0 * M_PI * static_cast<double> (j) / kFine));
    }
  }
  return out;
}

} // namespace superquadric
} // namespace pcl
