/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/superquadric/simulation/ray_casting.h>
#include <pcl/superquadric/common/superquadric.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief Strength of the per-part perturbations away from the ideal model ("the figurine cannot be perfectly
  * modelled by superquadrics"). All zero = ideal parts. The random values are drawn uniformly in
  * [-level, level] (bumps: fixed amplitude, random pattern). See
  * docs/formats/scene_format.md#realism-part-deformations.
  */
struct DeformationLevels
{
  /** \brief Relative size jitter: a_i *= 1 + U(-size, size). */
  double size {0.0};
  /** \brief Absolute shape jitter: e_i += U(-shape, shape), clamped to [0.1, max(2, e_i)]. */
  double shape {0.0};
  /** \brief Tapering: K_x, K_y ~ U(-taper, taper), |K| <= 1. */
  double taper {0.0};
  /** \brief Bending: bend angle over the half length a3, radians; curvature k = U(-bend, bend) / a3. */
  double bend {0.0};
  /** \brief Surface bumps: relative radial amplitude (a fraction of the local radius: along the smallest semi-axis this
    * is that fraction of the part's smallest size). */
  double bumps {0.0};

  /** \brief All zero. */
  static DeformationLevels ideal () { return {}; }
  /** \brief Defaults of the "realistic" level: size 0.1, shape 0.1, taper 0.2, bend 0.1 rad, bumps 0.02. */
  static DeformationLevels realistic () { return {0.1, 0.1, 0.2, 0.1, 0.02}; }
  /** \brief True when every level is zero. */
  bool isIdeal () const { return size == 0.0 && shape == 0.0 && taper == 0.0 && bend == 0.0 && bumps == 0.0; }
};

/** \brief One low-frequency sinusoid of the bump pattern over directions u: weight * sin(frequency * dot(direction,
  * u) + phase). */
struct BumpWave
{
  /** \brief Unit direction of the wave. */
  Eigen::Vector3d direction {Eigen::Vector3d::UnitZ ()};
  /** \brief Frequency: the factor of dot(direction, u) inside the sine. */
  double frequency {1.0};
  /** \brief Phase, radians. */
  double phase {0.0};
  /** \brief Weight of the wave in the sum. */
  double weight {1.0};
};

/** \brief Shape perturbations of one part, in the order applied to the ideal superquadric (local frame):
  * 1. bumps: radial scaling by b(u) = 1 + amplitude * n(u), n in [-1, 1] a normalised sum of \c waves;
  * 2. tapering along local z: x' = (K_x z / a3 + 1) x, y' = (K_y z / a3 + 1) y;
  * 3. circular bending of the z axis in the x-z plane with curvature k (radius 1/k, towards +x for k > 0).
  * (Size and shape jitter change the Superquadric itself.)
  */
struct PartDeformation
{
  /** \brief Tapering factor K_x along local x, |K_x| <= 1. */
  double taper_x {0.0};
  /** \brief Tapering factor K_y along local y, |K_y| <= 1. */
  double taper_y {0.0};
  /** \brief Curvature of the bent z axis, 1/length. */
  double bend_curvature {0.0};
  /** \brief Relative radial bump amplitude: the surface point at radius r moves by up to amplitude * r. */
  double bump_amplitude {0.0};
  /** \brief The sinusoids of the bump pattern. */
  std::vector<BumpWave> waves;

  /** \brief True when nothing is deformed. */
  bool isIdentity () const
  {
    return taper_x == 0.0 && taper_y == 0.0 && bend_curvature == 0.0 && (bump_amplitude == 0.0 || waves.empty ());
  }
};

/** \brief A superquadric with a PartDeformation, as an implicit inside-outside function in its local frame:
  * a point is mapped through the inverse bend and inverse taper (closed form) and the bumps scale its radial
  * coordinate, so f = log F(undeformed point) - (2 / e1) log b(u). With an identity deformation this is exactly
  * the superquadric's log F.
  */
class DeformedSuperquadric
{
public:
  DeformedSuperquadric () { update (); }
  explicit DeformedSuperquadric (const Superquadric &sq, const PartDeformation &deformation = {});

  /** \brief The (possibly jittered) underlying superquadric: size, shape and pose. */
  const Superquadric &superquadric () const { return sq_; }
  /** \brief The deformation. */
  const PartDeformation &deformation () const { return def_; }
  /** \brief True when the deformation is the identity. */
  bool isIdeal () const { return ideal_; }

  /** \brief Forward deformation of a point of the ideal superquadric (local frame). */
  Eigen::Vector3d deformLocal (const Eigen::Vector3d &p) const;
  /** \brief Inverse bend and inverse taper of a local point (bumps are not a point map). */
  Eigen::Vector3d undeformLocal (const Eigen::Vector3d &p) const;

  /** \brief The deformed log inside-outside function at a local point (< 0 inside, 0 on, > 0 outside). */
  double logInsideOutsideLocal (const Eigen::Vector3d &local) const;
  /** \brief The deformed log inside-outside function at a world point. */
  double logInsideOutside (const Eigen::Vector3d &world) const
  {
    return logInsideOutsideLocal (sq_.toLocal (world));
  }

  /** \brief Conservative bounding box of the deformed surface in the local frame. */
  const Eigen::AlignedBox3d &localBounds () const { return local_bounds_; }
  /** \brief Conservative axis-aligned bounding box of the deformed surface in world coordinates. */
  Eigen::AlignedBox3d worldBounds () const;

  /** \brief First intersection with a ray in [t_min, t_max] (see intersectRaySuperquadric()). Ideal parts with
    * e1, e2 <= 2 are quasi-convex along any line, so fewer samples are used for them. */
  bool intersectRay (const Eigen::Vector3d &origin, const Eigen::Vector3d &direction, double t_min, double t_max,
                     double &t) const;

private:
  void update ();
  double bumpFactor (const Eigen::Vector3d &q) const;

  Superquadric sq_;
  PartDeformation def_;
  bool ideal_ {true};
  bool quasi_convex_ {true};
  Eigen::Vector3d log_size_ {Eigen::Vector3d::Zero ()};
  double inv_e1_ {1.0}, inv_e2_ {1.0}, e2_over_e1_ {1.0};
  double bump_scale_ {0.0}, bump_norm_ {1.0};
  Eigen::AlignedBox3d local_bounds_;
};

/** \brief A reproducible random perturbation of an ideal part: jitters size and shape, draws taper, bend and a
  * bump pattern from \a levels. The same (ideal, levels, seed) always gives the same part; all-zero levels
  * return the ideal part unchanged.
  */
DeformedSuperquadric
makeDeformedPart (const Superquadric &ideal, const DeformationLevels &levels, std::uint64_t seed);

/** \brief 64-bit mixing hash (SplitMix64 finaliser) used for reproducible per-part and per-pixel seeds. */
inline std::uint64_t
mixHash (std::uint64_t x)
{
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

} // namespace superquadric
} // namespace pcl
