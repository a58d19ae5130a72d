/*
 * Test support: synthetic superquadric clouds with noise, outliers and one-sided views, and the surface
 * comparison (symmetric Chamfer distance) used by the accuracy tests. Deterministic for a given seed.
 */
#pragma once

#include <pcl/superquadric/common/superquadric.h>
#include <pcl/superquadric/common/surface_sampling.h>

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <vector>

namespace pcl
{
namespace superquadric
{
namespace test
{
/** Uniformly random rotation (from a random unit quaternion). */
inline Eigen::Matrix3d
randomRotation (std::mt19937 &rng)
{
  std::normal_distribution<double> n (0.0, 1.0);
  Eigen::Quaterniond q (n (rng), n (rng), n (rng), n (rng));
  q.normalize ();
  return q.toRotationMatrix ();
}

inline Eigen::Matrix3Xd
toMatrix (const std::vector<SurfaceSample> &samples)
{
  Eigen::Matrix3Xd m (3, samples.size ());
  for (std::size_t i = 0; i < samples.size (); ++i)
    m.col (i) = samples[i].point;
  return m;
}

/** Adds Gaussian noise of standard deviation \a sigma to each coordinate. */
inline Eigen::Matrix3Xd
addNoise (Eigen::Matrix3Xd m, double sigma, std::uint32_t seed)
{
  if (sigma <= 0.0)
    return m;
  std::mt19937 rng (seed);
  std::normal_distribution<double> n (0.0, sigma);
  for (Eigen::Index i = 0; i < m.cols (); ++i)
    m.col (i) += Eigen::Vector3d (n (rng), n (rng), n (rng));
  return m;
}

/** Surface points with Gaussian noise of standard deviation \a sigma on each coordinate. */
inline Eigen::Matrix3Xd
noisySurface (const Superquadric &sq, std::size_t count, double sigma, std::uint32_t seed)
{
  return addNoise (toMatrix (sampleSurfaceUniform (sq, count, seed)), sigma, seed ^ 0x9e3779b9u);
}

/** The half of the surface that faces a viewer in direction \a view_dir (pointing from sensor to object). */
inline Eigen::Matrix3Xd
oneSidedSurface (const Superquadric &sq, std::size_t count, double sigma, const Eigen::Vector3d &view_dir,
                 std::uint32_t seed)
{
  std::vector<SurfaceSample> all = sampleSurfaceUniform (sq, 2 * count + 64, seed);
  std::vector<SurfaceSample> visible;
  for (const SurfaceSample &s : all)
    if (s.normal.dot (view_dir) < 0.0 && visible.size () < count)
      visible.push_back (s);
  return addNoise (toMatrix (visible), sigma, seed ^ 0x85ebca6bu);
}

/** Appends \a ratio * cols outliers drawn uniformly in the bounding box of \a points scaled by \a box_scale. */
inline Eigen::Matrix3Xd
withOutliers (const Eigen::Matrix3Xd &points, double ratio, double box_scale, std::uint32_t seed)
{
  const Eigen::Vector3d lo = points.rowwise ().minCoeff ();
  const Eigen::Vector3d hi = points.rowwise ().maxCoeff ();
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const Eigen::Vector3d half = 0.5 * box_scale * (hi - lo);
  // ratio is the fraction of outliers in the result: n_out = ratio / (1 - ratio) * n_in
  const auto n_out = static_cast<Eigen::Index> (std::round (ratio / (1.0 - ratio) * points.cols ()));
  Eigen::Matrix3Xd out (3, points.cols () + n_out);
  out.leftCols (points.cols ()) = points;
  std::mt19937 rng (seed ^ 0xc2b2ae35u);
  std::uniform_real_distribution<double> u (-1.0, 1.0);
  for (Eigen::Index i = 0; i < n_out; ++i)
    out.col (points.cols () + i) = centre + Eigen::Vector3d (u (rng) * half[0], u (rng) * half[1], u (rng) * half[2]);
  return out;
}

/** Mean symmetric Chamfer distance between two point sets (brute force). */
inline double
chamfer (const Eigen::Matrix3Xd &a, const Eigen::Matrix3Xd &b)
{
  auto one_way = [] (const Eigen::Matrix3Xd &from, const Eigen::Matrix3Xd &to) {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < from.cols (); ++i)
      sum += std::sqrt ((to.colwise () - from.col (i)).colwise ().squaredNorm ().minCoeff ());
    return sum / from.cols ();
  };
  return 0.5 * (one_way (a, b) + one_way (b, a));
}

/** Chamfer distance between the surfaces of two superquadrics, each sampled with \a count points. */
inline double
surfaceChamfer (const Superquadric &a, const Superquadric &b, std::size_t count, std::uint32_t seed)
{
  return chamfer (toMatrix (sampleSurfaceUniform (a, count, seed)),
                  toMatrix (sampleSurfaceUniform (b, count, seed + 1)));
}

} // namespace test
} // namespace superquadric
} // namespace pcl
