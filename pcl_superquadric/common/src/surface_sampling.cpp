/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/common/surface_sampling.h>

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
constexpr int kNodes = 96;     // parameter-grid resolution of the area-uniform sampler
constexpr int kFineNodes = 1024; // resolution of the arc-length tables of the equal-distance sampler

/** Sorted unique nodes (tiny spacings are kept: at small exponents the surface moves a lot there). */
std::vector<double>
sortedUnique (std::vector<double> v)
{
  std::sort (v.begin (), v.end ());
  std::vector<double> out;
  for (double x : v)
    if (out.empty () || x > out.back ())
      out.push_back (x);
  return out;
}

/** Latitude nodes in [-pi/2, pi/2]: uniform in eta, plus the eta of uniform steps in z (sin^e1 eta) and in the
  * radial term (cos^e1 eta), so that cells stay small where the signed powers vary fast (small exponents). */
std::vector<double>
etaNodes (double e1, int nodes = kNodes)
{
  std::vector<double> v;
  for (int i = 0; i <= nodes; ++i)
  {
    const double t = static_cast<double> (i) / nodes;
    v.push_back (-M_PI / 2.0 + M_PI * t);
    const double u = 2.0 * t - 1.0; // uniform z / a3
    v.push_back (std::asin (std::clamp (signedPow (u, 1.0 / e1), -1.0, 1.0)));
    const double c = std::acos (std::clamp (std::pow (t, 1.0 / e1), 0.0, 1.0)); // uniform cos^e1 eta
    v.push_back (c);
    v.push_back (-c);
  }
  return sortedUnique (v);
}

/** Longitude nodes in [-pi, pi]: uniform in omega, plus uniform steps of cos^e2 and sin^e2. */
std::vector<double>
omegaNodes (double e2, int nodes = kNodes)
{
  std::vector<double> v;
  for (int i = 0; i <= 2 * nodes; ++i)
    v.push_back (-M_PI + M_PI * i / nodes);
  for (int i = 0; i <= nodes; ++i)
  {
    const double u = std::clamp (signedPow (2.0 * i / nodes - 1.0, 1.0 / e2), -1.0, 1.0);
    const double a = std::acos (u); // cos omega = u, omega in [0, pi]
    const double b = std::asin (u); // sin omega = u, omega in [-pi/2, pi/2]
    for (double w : {a, -a, b, (b >= 0.0 ? M_PI - b : -M_PI - b)})
      v.push_back (w);
  }
  return sortedUnique (v);
}

/** The parameter grid and the area of each of its cells (row-major over eta, omega). */
struct ParameterGrid
{
  std::vector<double> eta;
  std::vector<double> omega;
  std::vector<double> area;
};

ParameterGrid
makeGrid (const Superquadric &model)
{
  ParameterGrid g {etaNodes (model.getEpsilon1 ()), omegaNodes (model.getEpsilon2 ()), {}};
  const std::size_t ne = g.eta.size (), nw = g.omega.size ();
  std::vector<Eigen::Vector3d> p (ne * nw);
  for (std::size_t i = 0; i < ne; ++i)
    for (std::size_t j = 0; j < nw; ++j)
      p[i * nw + j] = model.surfacePoint (g.eta[i], g.omega[j]);
  g.area.resize ((ne - 1) * (nw - 1));
  for (std::size_t i = 0; i + 1 < ne; ++i)
    for (std::size_t j = 0; j + 1 < nw; ++j)
    {
      const Eigen::Vector3d &p00 = p[i * nw + j];
      const Eigen::Vector3d &p01 = p[i * nw + j + 1];
      const Eigen::Vector3d &p10 = p[(i + 1) * nw + j];
      const Eigen::Vector3d &p11 = p[(i + 1) * nw + j + 1];
      g.area[i * (nw - 1) + j] =
          0.5 * ((p10 - p00).cross (p11 - p00).norm () + (p11 - p00).cross (p01 - p00).norm ());
    }
  return g;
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
  const ParameterGrid grid = makeGrid (model);
  double total = 0.0;
  for (double a : grid.area)
    total += a;
  return total;
}

std::vector<SurfaceSample>
sampleSurfaceUniform (const Superquadric &model, std::size_t count, std::uint32_t seed)
{
  std::vector<SurfaceSample> out;
  if (count == 0 || !model.isValid ())
    return out;
  const ParameterGrid grid = makeGrid (model);
  const std::vector<double> &area = grid.area;
  const std::size_t cells_per_row = grid.omega.size () - 1;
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
    const std::size_t i = cell / cells_per_row;
    const std::size_t j = cell % cells_per_row;
    const double eta = grid.eta[i] + unit (rng) * (grid.eta[i + 1] - grid.eta[i]);
    const double omega = grid.omega[j] + unit (rng) * (grid.omega[j + 1] - grid.omega[j]);
    out.push_back (makeSample (model, eta, omega));
  }
  return out;
}

/** Cumulative arc length along a polyline of parameter nodes; \a point maps a node value to a surface point. */
template <typename PointOf>
std::vector<double>
arcLengths (const std::vector<double> &nodes, PointOf point)
{
  std::vector<double> arc (nodes.size (), 0.0);
  for (std::size_t i = 1; i < nodes.size (); ++i)
    arc[i] = arc[i - 1] + point (nodes[i - 1], nodes[i]);
  return arc;
}

/** The parameter at arc length \a target, interpolating linearly between nodes. */
double
parameterAt (const std::vector<double> &nodes, const std::vector<double> &arc, double target)
{
  const std::size_t k = std::min<std::size_t> (
      std::max<std::ptrdiff_t> (std::lower_bound (arc.begin (), arc.end (), target) - arc.begin (), 1),
      arc.size () - 1);
  const double span = arc[k] - arc[k - 1];
  const double t = span > 0.0 ? std::clamp ((target - arc[k - 1]) / span, 0.0, 1.0) : 0.0;
  return nodes[k - 1] + t * (nodes[k] - nodes[k - 1]);
}

std::vector<SurfaceSample>
sampleSurfaceEqualDistance (const Superquadric &model, double spacing, std::size_t max_points)
{
  std::vector<SurfaceSample> out;
  if (!(spacing > 0.0) || !std::isfinite (spacing) || !model.isValid ())
    return out;
  // Meridian arc length, taking at each step the longest of a few meridians so spacing is never exceeded.
  const double meridians[] = {0.0, M_PI / 4.0, M_PI / 2.0, 3.0 * M_PI / 4.0, M_PI, -M_PI / 2.0, -M_PI / 4.0,
                              -3.0 * M_PI / 4.0};
  const std::vector<double> eta_nodes = etaNodes (model.getEpsilon1 (), kFineNodes);
  const std::vector<double> omega_nodes = omegaNodes (model.getEpsilon2 (), kFineNodes);
  const std::vector<double> arc = arcLengths (eta_nodes, [&] (double e0, double e1) {
    double step = 0.0;
    for (double w : meridians)
      step = std::max (step, (model.surfacePoint (e1, w) - model.surfacePoint (e0, w)).norm ());
    return step;
  });
  // Counts are clamped to the cap in floating point first: a tiny spacing would overflow the int conversion
  // (undefined behaviour, in practice a negative count and a 2-point "surface").
  const auto clampedCount = [max_points] (double n) {
    const double cap = static_cast<double> (std::min<std::size_t> (max_points, 1u << 30));
    return std::max (1, static_cast<int> (std::min (n, cap)));
  };
  const int rings = clampedCount (std::ceil (arc.back () / spacing));
  for (int r = 0; r <= rings && out.size () < max_points; ++r)
  {
    if (r == 0 || r == rings)
    {
      out.push_back (makeSample (model, r == 0 ? -M_PI / 2.0 : M_PI / 2.0, 0.0));
      continue;
    }
    const double eta = parameterAt (eta_nodes, arc, arc.back () * r / rings);
    const std::vector<double> ring = arcLengths (omega_nodes, [&] (double w0, double w1) {
      return (model.surfacePoint (eta, w1) - model.surfacePoint (eta, w0)).norm ();
    });
    const int count = clampedCount (std::round (ring.back () / spacing));
    for (int k = 0; k < count && out.size () < max_points; ++k)
      out.push_back (makeSample (model, eta, parameterAt (omega_nodes, ring, ring.back () * k / count)));
  }
  return out;
}

} // namespace superquadric
} // namespace pcl
