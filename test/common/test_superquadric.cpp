/*
 * Geometry of the superquadric value type: inside-outside function, distances, parametric surface, volume,
 * inertia, poles and the ZYZ convention.
 */
#include <pcl/superquadric/common/superquadric.h>
#include <pcl/superquadric/common/surface_sampling.h>

#include "synthetic_clouds.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace pcl::superquadric;

namespace
{
struct PaperPart
{
  const char *name;
  double a1, a2, a3, e1, e2, volume;
};

// Table 2 of Krivic & Solina (2004): sizes, shapes and the printed volumes of the figurine's parts.
const PaperPart kTable2[] = {{"head", 8, 8, 10, 0.7, 1.0, 3185},   {"torso", 14, 10, 15, 0.3, 0.9, 13077},
                             {"upper arm", 5, 5, 13, 0.1, 1.0, 2027}, {"thigh", 7, 7, 17, 0.3, 1.0, 4995},
                             {"forearm", 5, 5, 10, 0.1, 1.0, 1559},   {"shank", 6, 6, 17, 0.3, 1.0, 3670}};

Superquadric
posed (const Eigen::Vector3d &a, double e1, double e2, std::uint32_t seed)
{
  std::mt19937 rng (seed);
  return Superquadric (a, e1, e2, Eigen::Vector3d (0.3, -2.0, 5.0), test::randomRotation (rng));
}
} // namespace

TEST (Superquadric, Table2VolumesWithinOnePercent)
{
  for (const PaperPart &p : kTable2)
  {
    const Superquadric sq (Eigen::Vector3d (p.a1, p.a2, p.a3), p.e1, p.e2);
    EXPECT_NEAR (sq.volume (), p.volume, 0.01 * p.volume) << p.name;
  }
}

TEST (Superquadric, InsideOutsideIsOneOnTheParametricSurface)
{
  for (double e1 : {0.1, 0.3, 0.7, 1.0, 1.5, 1.9})
    for (double e2 : {0.1, 0.5, 1.0, 1.9})
    {
      const Superquadric sq = posed (Eigen::Vector3d (1.0, 0.6, 1.5), e1, e2, 7);
      for (const SurfaceSample &s : sampleSurfaceUniform (sq, 300, 11))
      {
        EXPECT_NEAR (sq.insideOutside (s.point), 1.0, 1e-6) << "e=" << e1 << "," << e2;
        EXPECT_NEAR (sq.radialDistance (s.point), 0.0, 1e-6);
      }
    }
}

TEST (Superquadric, InsideOutsideOrdersInsideAndOutside)
{
  const Superquadric sq = posed (Eigen::Vector3d (1.0, 0.6, 1.5), 0.5, 1.2, 3);
  for (const SurfaceSample &s : sampleSurfaceUniform (sq, 200, 5))
  {
    const Eigen::Vector3d c = sq.getTranslation ();
    EXPECT_LT (sq.insideOutside (c + 0.9 * (s.point - c)), 1.0);
    EXPECT_GT (sq.insideOutside (c + 1.1 * (s.point - c)), 1.0);
    EXPECT_LT (sq.signedRadialDistance (c + 0.9 * (s.point - c)), 0.0);
    EXPECT_NEAR (sq.signedRadialDistance (c + 1.5 * (s.point - c)), 0.5 * (s.point - c).norm (), 1e-9);
  }
}

TEST (Superquadric, StableAtCentreAxesAndFarAway)
{
  for (double e1 : {0.1, 1.0, 1.9})
    for (double e2 : {0.1, 1.0, 1.9})
    {
      const Superquadric sq (Eigen::Vector3d (1.0, 2.0, 3.0), e1, e2);
      const Eigen::Vector3d probes[] = {{0, 0, 0},       {1e-300, 0, 0}, {0.5, 0, 0},  {0, 0, 7},
                                        {0, -1e-12, 0},  {1e6, 1e6, 1e6}, {1e12, 0, 1}, {-1e15, 3, -1e15}};
      for (const Eigen::Vector3d &p : probes)
      {
        EXPECT_TRUE (std::isfinite (sq.logInsideOutside (p))) << p.transpose ();
        EXPECT_TRUE (std::isfinite (sq.insideOutsidePowE1 (p))) << p.transpose ();
        EXPECT_TRUE (std::isfinite (sq.radialDistance (p))) << p.transpose ();
      }
      EXPECT_LT (sq.insideOutside (Eigen::Vector3d::Zero ()), 1e-6);
      EXPECT_NEAR (sq.radialDistance (Eigen::Vector3d (0, 0, 7)), 4.0, 1e-9);
      EXPECT_NEAR (sq.radialDistance (Eigen::Vector3d (1e6, 0, 0)), 1e6 - 1.0, 1e-3);
    }
}

TEST (Superquadric, EulerZYZRoundTrip)
{
  std::mt19937 rng (1);
  std::uniform_real_distribution<double> angle (-M_PI, M_PI);
  std::uniform_real_distribution<double> tilt (0.0, M_PI);
  for (int k = 0; k < 500; ++k)
  {
    const Eigen::Vector3d a (angle (rng), tilt (rng), angle (rng));
    const Eigen::Matrix3d r = rotationFromEulerZYZ (a);
    const Eigen::Vector3d back = eulerZYZFromRotation (r);
    EXPECT_TRUE (rotationFromEulerZYZ (back).isApprox (r, 1e-9));
    if (a[1] > 1e-3 && a[1] < M_PI - 1e-3)
      EXPECT_TRUE (back.isApprox (a, 1e-9)) << a.transpose () << " vs " << back.transpose ();
  }
  // Singular cases: theta = 0 and theta = pi keep the rotation.
  for (double theta : {0.0, M_PI})
  {
    const Eigen::Matrix3d r = rotationFromEulerZYZ (0.7, theta, -0.2);
    EXPECT_TRUE (rotationFromEulerZYZ (eulerZYZFromRotation (r)).isApprox (r, 1e-9));
  }
  // The convention itself: R = Rz(phi) Ry(theta) Rz(psi) maps local z to (cos phi sin theta, sin phi sin theta, cos theta).
  const Eigen::Vector3d z = rotationFromEulerZYZ (0.4, 0.9, 1.3) * Eigen::Vector3d::UnitZ ();
  EXPECT_TRUE (z.isApprox (Eigen::Vector3d (std::cos (0.4) * std::sin (0.9), std::sin (0.4) * std::sin (0.9), std::cos (0.9)), 1e-12));
}

TEST (Superquadric, ParametersRoundTrip)
{
  const Superquadric sq = posed (Eigen::Vector3d (1.0, 0.6, 1.5), 0.5, 1.2, 9);
  const Superquadric back = Superquadric::fromParameters (sq.toParameters ());
  EXPECT_TRUE (back.getRotation ().isApprox (sq.getRotation (), 1e-12));
  EXPECT_TRUE (back.getTranslation ().isApprox (sq.getTranslation ()));
  EXPECT_TRUE (back.getSize ().isApprox (sq.getSize ()));
}

TEST (Superquadric, VolumeAndInertiaMatchMonteCarlo)
{
  std::mt19937 rng (17);
  for (const auto &shape : {std::make_pair (0.3, 0.9), std::make_pair (1.0, 1.0), std::make_pair (0.1, 1.0),
                            std::make_pair (1.6, 0.4)})
  {
    const Superquadric sq (Eigen::Vector3d (1.0, 0.6, 1.5), shape.first, shape.second);
    std::uniform_real_distribution<double> ux (-1.0, 1.0), uy (-0.6, 0.6), uz (-1.5, 1.5);
    const int n = 400000;
    int inside = 0;
    Eigen::Vector3d second = Eigen::Vector3d::Zero ();
    for (int i = 0; i < n; ++i)
    {
      const Eigen::Vector3d p (ux (rng), uy (rng), uz (rng));
      if (sq.insideOutside (p) <= 1.0)
      {
        ++inside;
        second += p.cwiseProduct (p);
      }
    }
    const double box = 2.0 * 1.2 * 3.0;
    const double volume = box * inside / n;
    second *= box / n;
    const Eigen::Vector3d inertia (second[1] + second[2], second[0] + second[2], second[0] + second[1]);
    EXPECT_NEAR (sq.volume (), volume, 0.01 * volume) << shape.first << "," << shape.second;
    EXPECT_TRUE (sq.principalMoments ().isApprox (inertia, 0.02))
        << sq.principalMoments ().transpose () << " vs " << inertia.transpose ();
  }
}

TEST (Superquadric, MainAxisAndPoles)
{
  const Superquadric sq = posed (Eigen::Vector3d (1.0, 0.6, 3.0), 0.5, 1.0, 4);
  EXPECT_EQ (sq.minimalInertiaAxisIndex (), 2);
  const auto poles = sq.poles ();
  EXPECT_NEAR (sq.insideOutside (poles[0]), 1.0, 1e-9);
  EXPECT_NEAR (sq.insideOutside (poles[1]), 1.0, 1e-9);
  EXPECT_NEAR ((poles[0] - poles[1]).norm (), 6.0, 1e-9);
  const Superquadric flat (Eigen::Vector3d (3.0, 1.0, 1.0), 1.0, 1.0);
  EXPECT_EQ (flat.minimalInertiaAxisIndex (), 0);
}

TEST (Superquadric, NormalsAreOutwardAndUnit)
{
  const Superquadric sq = posed (Eigen::Vector3d (1.0, 0.6, 1.5), 0.4, 1.3, 2);
  for (const SurfaceSample &s : sampleSurfaceUniform (sq, 300, 3))
  {
    EXPECT_NEAR (s.normal.norm (), 1.0, 1e-9);
    EXPECT_GT (sq.insideOutside (s.point + 1e-3 * s.normal), 1.0);
  }
}

TEST (Superquadric, NormalAtMatchesTheParametricNormalAlongTheRay)
{
  std::mt19937 rng (11);
  std::uniform_real_distribution<double> eta (-1.5, 1.5), omega (-3.1, 3.1);
  for (const auto &e : std::vector<std::pair<double, double>> {{0.1, 0.1}, {0.5, 1.2}, {1.0, 1.0}, {1.9, 0.3}})
  {
    const Superquadric sq (Eigen::Vector3d (2.0, 1.0, 3.0), e.first, e.second, Eigen::Vector3d (1.0, -2.0, 0.5),
                           rotationFromEulerZYZ (0.3, 1.1, -0.7));
    for (int k = 0; k < 300; ++k)
    {
      const double a = eta (rng), b = omega (rng);
      const Eigen::Vector3d on = sq.surfacePoint (a, b);
      const Eigen::Vector3d expected = sq.surfaceNormal (a, b);
      for (double scale : {0.5, 1.0, 2.0}) // the direction is the same all along the ray from the centre
      {
        const Eigen::Vector3d p = sq.getTranslation () + scale * (on - sq.getTranslation ());
        const Eigen::Vector3d n = sq.normalAt (p);
        ASSERT_NEAR (n.norm (), 1.0, 1e-9);
        ASSERT_GT (n.dot (expected), 0.999) << "e " << e.first << "," << e.second << " eta " << a << " omega " << b;
      }
    }
  }
  const Superquadric sphere (Eigen::Vector3d::Ones (), 1.0, 1.0, Eigen::Vector3d::Zero (), Eigen::Matrix3d::Identity ());
  EXPECT_TRUE (sphere.normalAt (Eigen::Vector3d::Zero ()).allFinite ());
}

TEST (Superquadric, EqualDistanceSamplingIsEven)
{
  const Superquadric sq = posed (Eigen::Vector3d (1.0, 0.6, 1.5), 0.5, 1.2, 8);
  const double spacing = 0.05;
  const auto samples = sampleSurfaceEqualDistance (sq, spacing);
  ASSERT_GT (samples.size (), 100u);
  // Every point lies on the surface, and no surface point is far from a sample.
  for (const SurfaceSample &s : samples)
    EXPECT_NEAR (sq.insideOutside (s.point), 1.0, 1e-6);
  const Eigen::Matrix3Xd grid = test::toMatrix (samples);
  for (const SurfaceSample &probe : sampleSurfaceUniform (sq, 300, 1))
    EXPECT_LT ((grid.colwise () - probe.point).colwise ().norm ().minCoeff (), 1.5 * spacing);
  // The count matches the area / spacing^2 estimate within a factor of two.
  const double expected = surfaceArea (sq) / (spacing * spacing);
  EXPECT_GT (samples.size (), 0.5 * expected);
  EXPECT_LT (samples.size (), 2.0 * expected);
}

TEST (SurfaceSampling, UniformByAreaEvenForSmallExponents)
{
  // A cylinder (e1 = 0.1): the side's middle band |z| < a3/2 holds half the side area.
  const Superquadric cylinder (Eigen::Vector3d (1.0, 1.0, 2.0), 0.1, 1.0);
  const auto c = sampleSurfaceUniform (cylinder, 20000, 3);
  const double area = surfaceArea (cylinder);
  const double side = 2.0 * M_PI * 1.0 * 4.0;
  int band = 0;
  for (const SurfaceSample &s : c)
    band += std::abs (s.point.z ()) < 1.0;
  EXPECT_NEAR (band / 20000.0, 0.5 * side / area, 0.02);
  // A near-cube (e1 = e2 = 0.1): each face pair holds about a third of the points, and no face has a gap.
  const Superquadric cube (Eigen::Vector3d (1.0, 1.0, 1.0), 0.1, 0.1);
  const auto b = sampleSurfaceUniform (cube, 20000, 4);
  int on_x = 0;
  for (const SurfaceSample &s : b)
    on_x += std::abs (s.point.x ()) > 0.97;
  EXPECT_NEAR (on_x / 20000.0, 1.0 / 3.0, 0.03);
  const Eigen::Matrix3Xd m = test::toMatrix (b);
  for (double u = -0.8; u <= 0.8; u += 0.2)
    for (double v = -0.8; v <= 0.8; v += 0.2)
    {
      const Eigen::Vector3d probe (1.0, u, v); // on the +x face
      EXPECT_LT ((m.colwise () - probe).colwise ().norm ().minCoeff (), 0.06) << u << "," << v;
    }
}

TEST (SurfaceSampling, EqualDistanceCoversSmallExponentShapes)
{
  const Superquadric cylinder (Eigen::Vector3d (1.0, 1.0, 2.0), 0.1, 1.0);
  const double spacing = 0.1;
  const Eigen::Matrix3Xd m = test::toMatrix (sampleSurfaceEqualDistance (cylinder, spacing));
  for (const SurfaceSample &probe : sampleSurfaceUniform (cylinder, 500, 9))
    EXPECT_LT ((m.colwise () - probe.point).colwise ().norm ().minCoeff (), 1.5 * spacing);
}

// A spacing so small that the ring count overflows an int used to give a 2-point "surface" (undefined behaviour;
// found by the bad-input corpus, pcl_sq_fit -surface -spacing 1e-30): the cap must be reached instead.
TEST (Superquadric, EqualDistanceSamplingTinySpacingReachesTheCap)
{
  const Superquadric sq = posed (Eigen::Vector3d (1.0, 0.6, 1.5), 0.5, 1.2, 3);
  EXPECT_EQ (sampleSurfaceEqualDistance (sq, 1e-30, 1000).size (), 1000u);
  EXPECT_EQ (sampleSurfaceEqualDistance (sq, 1e-12, 500).size (), 500u);
}

namespace
{
/** Euclidean distance from \a p to the surface, by brute force over dense samples uniform by area (an upper
  * bound, within about their spacing). */
double
bruteForceDistance (const std::vector<SurfaceSample> &surface, const Eigen::Vector3d &p)
{
  double best = std::numeric_limits<double>::infinity ();
  for (const SurfaceSample &s : surface)
    best = std::min (best, (s.point - p).squaredNorm ());
  return std::sqrt (best);
}
} // namespace

TEST (Superquadric, ApproximateDistanceFollowsTheEuclideanDistanceWhereTheRadialOneOverstatesIt)
{
  // An elongated smooth part (a limb): points 0.05 off the surface along its normal are 0.05 from it.
  const Superquadric sq = posed (Eigen::Vector3d (1.0, 1.0, 5.0), 0.6, 1.0, 4);
  int close = 0, total = 0, radial_overstates = 0;
  for (const SurfaceSample &s : sampleSurfaceUniform (sq, 400, 5))
    for (double offset : {-0.05, 0.05})
    {
      const Eigen::Vector3d p = s.point + offset * s.normal;
      const double approximate = sq.signedApproximateDistance (p);
      ++total;
      if (std::abs (approximate - offset) <= 0.1 * std::abs (offset))
        ++close;
      if (sq.radialDistance (p) > 1.5 * std::abs (offset))
        ++radial_overstates;
      EXPECT_LE (std::abs (approximate), sq.radialDistance (p) + 1e-12);
      EXPECT_NEAR (sq.approximateDistance (p), std::abs (approximate), 1e-15);
    }
  EXPECT_GE (close, 0.95 * total);
  // Why the approximation exists: along most of the part the ray from the centre meets the surface obliquely.
  EXPECT_GE (radial_overstates, 0.5 * total);
}

TEST (Superquadric, ApproximateDistanceStaysNearTheEuclideanDistanceBeyondSharpEdges)
{
  // Around a near-box, the tangent plane where the ray meets the surface passes close to points far beyond an
  // edge; the approximation must not call them close (a fit would exploit it). On a convex superquadric it is at
  // least 0.8 times the Euclidean distance and at most the radial distance.
  std::mt19937 rng (17);
  std::uniform_real_distribution<double> u (-3.0, 3.0);
  for (const auto &e : std::vector<std::pair<double, double>> {{0.1, 0.1}, {0.3, 0.6}, {1.0, 1.0}})
  {
    const Superquadric sq (Eigen::Vector3d (1.0, 0.7, 1.4), e.first, e.second, Eigen::Vector3d (0.2, -0.1, 0.3),
                           rotationFromEulerZYZ (0.4, 0.9, -0.2));
    const std::vector<SurfaceSample> surface = sampleSurfaceUniform (sq, 100000, 3);
    for (int k = 0; k < 60; ++k)
    {
      const Eigen::Vector3d p = sq.getTranslation () + Eigen::Vector3d (u (rng), u (rng), u (rng));
      const double euclidean = bruteForceDistance (surface, p);
      const double approximate = sq.approximateDistance (p);
      EXPECT_GE (approximate, 0.8 * euclidean - 0.02) << "e " << e.first << "," << e.second << " p "
                                                      << p.transpose ();
      EXPECT_LE (approximate, sq.radialDistance (p) + 1e-12);
    }
  }
}
