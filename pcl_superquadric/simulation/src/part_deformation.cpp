/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/simulation/part_deformation.h>
#include <pcl/superquadric/common/math_utils.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace pcl
{
namespace superquadric
{
namespace
{
/** Returned for points where the inverse deformation is undefined (far outside the part). */
constexpr double kFarOutside = 50.0;

/** Uniform double in [0, 1) from a 64-bit engine, independent of the standard library's distributions. */
double
uniform01 (std::mt19937_64 &rng)
{
  return static_cast<double> (rng () >> 11) * (1.0 / 9007199254740992.0);
}

double
uniformSym (std::mt19937_64 &rng, double level)
{
  return level * (2.0 * uniform01 (rng) - 1.0);
}
} // namespace

DeformedSuperquadric::DeformedSuperquadric (const Superquadric &sq, const PartDeformation &deformation)
  : sq_ (sq), def_ (deformation)
{
  update ();
}

void
DeformedSuperquadric::update ()
{
  ideal_ = def_.isIdentity ();
  const Eigen::Vector3d a = sq_.getSize ();
  log_size_ = a.array ().log ().matrix ();
  inv_e1_ = 1.0 / sq_.getEpsilon1 ();
  inv_e2_ = 1.0 / sq_.getEpsilon2 ();
  e2_over_e1_ = sq_.getEpsilon2 () / sq_.getEpsilon1 ();
  quasi_convex_ = sq_.getEpsilon1 () <= 2.0 && sq_.getEpsilon2 () <= 2.0;
  bump_norm_ = 0.0;
  for (const BumpWave &w : def_.waves)
    bump_norm_ += std::abs (w.weight);
  bump_scale_ = (bump_norm_ > 0.0) ? def_.bump_amplitude / bump_norm_ : 0.0;
  if (bump_norm_ == 0.0)
    bump_norm_ = 1.0;

  if (ideal_)
  {
    local_bounds_ = Eigen::AlignedBox3d (-a, a);
    return;
  }
  // Conservative bounds: the bumped box, through taper and bend, sampled on a grid (taper is bilinear, the
  // bend's extremes are at the box's extreme x and z or at z = 0), padded.
  const Eigen::Vector3d b = a * (1.0 + std::abs (def_.bump_amplitude));
  Eigen::AlignedBox3d box;
  const int n = 8;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= 2 * n; ++k)
      {
        const Eigen::Vector3d p (b[0] * (2.0 * i / n - 1.0), b[1] * (2.0 * j / n - 1.0),
                                 b[2] * (1.0 * k / n - 1.0));
        box.extend (deformLocal (p));
      }
  const double pad = 0.02 * b.maxCoeff ();
  local_bounds_ = Eigen::AlignedBox3d (box.min ().array () - pad, box.max ().array () + pad);
}

Eigen::Vector3d
DeformedSuperquadric::deformLocal (const Eigen::Vector3d &p) const
{
  const double a3 = sq_.getSize ()[2];
  Eigen::Vector3d q = p * bumpFactor (p);
  q.x () *= def_.taper_x * q.z () / a3 + 1.0;
  q.y () *= def_.taper_y * q.z () / a3 + 1.0;
  const double k = def_.bend_curvature;
  if (k != 0.0)
  {
    const double s = k > 0.0 ? 1.0 : -1.0;
    const double r = 1.0 / std::abs (k);
    const double xs = s * q.x ();
    const double theta = q.z () / r;
    const double xb = r - (r - xs) * std::cos (theta);
    const double zb = (r - xs) * std::sin (theta);
    q.x () = s * xb;
    q.z () = zb;
  }
  return q;
}

Eigen::Vector3d
DeformedSuperquadric::undeformLocal (const Eigen::Vector3d &p) const
{
  Eigen::Vector3d q = p;
  const double k = def_.bend_curvature;
  if (k != 0.0)
  {
    const double s = k > 0.0 ? 1.0 : -1.0;
    const double r = 1.0 / std::abs (k);
    const double xs = s * q.x ();
    const double rho = std::hypot (r - xs, q.z ());
    const double theta = std::atan2 (q.z (), r - xs);
    q.x () = s * (r - rho);
    q.z () = r * theta;
  }
  const double a3 = sq_.getSize ()[2];
  const double dx = def_.taper_x * q.z () / a3 + 1.0;
  const double dy = def_.taper_y * q.z () / a3 + 1.0;
  q.x () = dx > 1e-9 ? q.x () / dx : std::numeric_limits<double>::infinity ();
  q.y () = dy > 1e-9 ? q.y () / dy : std::numeric_limits<double>::infinity ();
  return q;
}

double
DeformedSuperquadric::bumpFactor (const Eigen::Vector3d &q) const
{
  if (bump_scale_ == 0.0)
    return 1.0;
  const double r = q.norm ();
  if (!(r > 0.0))
    return 1.0;
  const Eigen::Vector3d u = q / r;
  double n = 0.0;
  for (const BumpWave &w : def_.waves)
    n += w.weight * std::sin (w.frequency * w.direction.dot (u) + w.phase);
  return 1.0 + bump_scale_ * n;
}

double
DeformedSuperquadric::logInsideOutsideLocal (const Eigen::Vector3d &local) const
{
  Eigen::Vector3d q = ideal_ ? local : undeformLocal (local);
  if (!q.allFinite ())
    return kFarOutside;
  const double lx = (safeLogAbs (q.x ()) - log_size_[0]) * 2.0 * inv_e2_;
  const double ly = (safeLogAbs (q.y ()) - log_size_[1]) * 2.0 * inv_e2_;
  const double lz = (safeLogAbs (q.z ()) - log_size_[2]) * 2.0 * inv_e1_;
  double f = logSumExp (e2_over_e1_ * logSumExp (lx, ly), lz);
  if (bump_scale_ != 0.0)
  {
    // F is homogeneous of degree 2/e1: F(q / b) = F(q) b^(-2/e1).
    const double b = bumpFactor (q);
    f -= 2.0 * inv_e1_ * std::log (std::max (b, 1e-6));
  }
  return f;
}

Eigen::AlignedBox3d
DeformedSuperquadric::worldBounds () const
{
  Eigen::AlignedBox3d world;
  for (int c = 0; c < 8; ++c)
    world.extend (sq_.toWorld (local_bounds_.corner (static_cast<Eigen::AlignedBox3d::CornerType> (c))));
  return world;
}

bool
DeformedSuperquadric::intersectRay (const Eigen::Vector3d &origin, const Eigen::Vector3d &direction, double t_min,
                                    double t_max, double &t) const
{
  if (!(t_max >= t_min))
    return false;
  const Eigen::Vector3d o = sq_.toLocal (origin);
  const Eigen::Vector3d d = sq_.getRotation ().transpose () * direction;
  Eigen::AlignedBox3d box = local_bounds_;
  if (ideal_)
    box = Eigen::AlignedBox3d (box.min () * (1.0 + 1e-9), box.max () * (1.0 + 1e-9));
  double t0, t1;
  if (!intersectRayAlignedBox (o, d, box, t0, t1))
    return false;
  t0 = std::max (t0, t_min);
  t1 = std::min (t1, t_max);
  if (t0 > t1)
    return false;
  RootSearchOptions options;
  if (ideal_ && quasi_convex_)
  {
    // Ideal convex parts: log F is quasi-convex along any line (its sublevel sets are scaled copies of the
    // convex solid), so a coarse sampling plus the golden-section refinement cannot miss a hit.
    options.samples = 8;
  }
  else
  {
    // Deformed (or non-convex) parts: samples at most a quarter of the smallest extent of the bounds apart
    // (half the smallest semi-axis), between 16 and 64 samples; the golden-section refinement around the
    // smallest sample still catches grazing rays.
    const double min_extent = local_bounds_.sizes ().minCoeff ();
    const double n = std::ceil (4.0 * (t1 - t0) / std::max (min_extent, 1e-300));
    options.samples = static_cast<int> (std::clamp (n, 16.0, 64.0));
  }
  const auto f = [&] (double s) { return logInsideOutsideLocal (o + s * d); };
  return findFirstRoot (f, t0, t1, options, t);
}

DeformedSuperquadric
makeDeformedPart (const Superquadric &ideal, const DeformationLevels &levels, std::uint64_t seed)
{
  if (levels.isIdeal ())
    return DeformedSuperquadric (ideal);
  std::mt19937_64 rng (mixHash (seed));
  Superquadric sq = ideal;
  Eigen::Vector3d a = ideal.getSize ();
  for (int i = 0; i < 3; ++i)
    a[i] *= 1.0 + uniformSym (rng, levels.size);
  const double e1 = std::clamp (ideal.getEpsilon1 () + uniformSym (rng, levels.shape), 0.1,
                                std::max (2.0, ideal.getEpsilon1 ()));
  const double e2 = std::clamp (ideal.getEpsilon2 () + uniformSym (rng, levels.shape), 0.1,
                                std::max (2.0, ideal.getEpsilon2 ()));
  sq.setSize (a);
  sq.setShape (e1, e2);
  PartDeformation def;
  const double taper = std::min (std::abs (levels.taper), 1.0);
  def.taper_x = uniformSym (rng, taper);
  def.taper_y = uniformSym (rng, taper);
  double k = uniformSym (rng, levels.bend) / a[2];
  // Keep the centre of curvature well outside the part, where the inverse bend is single valued.
  const double min_radius = 4.0 * a.maxCoeff () * (1.0 + taper);
  if (k != 0.0 && 1.0 / std::abs (k) < min_radius)
    k = (k > 0.0 ? 1.0 : -1.0) / min_radius;
  def.bend_curvature = k;
  if (levels.bumps != 0.0)
  {
    def.bump_amplitude = std::abs (levels.bumps);
    for (int i = 0; i < 4; ++i)
    {
      BumpWave w;
      Eigen::Vector3d v;
      do
        v = Eigen::Vector3d (2.0 * uniform01 (rng) - 1.0, 2.0 * uniform01 (rng) - 1.0, 2.0 * uniform01 (rng) - 1.0);
      while (v.squaredNorm () > 1.0 || v.squaredNorm () < 1e-6);
      w.direction = v.normalized ();
      w.frequency = 2.0 + 4.0 * uniform01 (rng);
      w.phase = 2.0 * M_PI * uniform01 (rng);
      w.weight = 0.5 + uniform01 (rng);
      def.waves.push_back (w);
    }
  }
  else
    def.bump_amplitude = 0.0;
  return DeformedSuperquadric (sq, def);
}

} // namespace superquadric
} // namespace pcl
