/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/segmentation/depth_quantisation.h>
#include <pcl/superquadric/segmentation/part_model_families.h>
#include <pcl/superquadric/segmentation/recover_and_select.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <tuple>
#include <utility>

using namespace pcl::superquadric;

namespace
{
constexpr double kFocal = 525.0;   // pixels
constexpr double kBaseline = 0.075; // m
constexpr double kDisparityStep = 1.0 / 8.0;

enum class Depth
{
  QUANTISED,  // depth from a disparity rounded to 1/8 pixel (a Kinect)
  CONTINUOUS, // the true depth plus Gaussian noise
  EXACT       // the true depth
};

/** A 160 x 120 range image of two planes (a slanted one at about 1 m, a fronto-parallel one at 1.2 m on the right
  * third), in world coordinates: the sensor sits at \a origin, rotated by \a rotation (its z axis looks along
  * rotation x (0, 0, 1)). Points are rounded to float like a cloud's. */
OrganizedPoints
twoPlanes (Depth mode, const Eigen::Vector3d &origin, const Eigen::Matrix3d &rotation, double noise = 0.0005)
{
  OrganizedPoints grid;
  grid.width = 160;
  grid.height = 120;
  grid.points.resize (160 * 120);
  grid.valid.assign (160 * 120, 1);
  grid.sensor_origin = origin;
  grid.sensor_axis = rotation * Eigen::Vector3d::UnitZ ();
  std::mt19937 rng (7);
  std::normal_distribution<double> gauss (0.0, noise);
  for (int v = 0; v < grid.height; ++v)
    for (int u = 0; u < grid.width; ++u)
    {
      const Eigen::Vector3d ray ((u - 80) / kFocal, (v - 60) / kFocal, 1.0);
      double z = u < 107 ? 1.0 / (1.0 - 0.8 * ray.x () - 0.3 * ray.y ()) : 1.2; // slanted plane, then a wall
      if (mode == Depth::QUANTISED)
      {
        const double disparity = std::round (kFocal * kBaseline / z / kDisparityStep) * kDisparityStep;
        z = kFocal * kBaseline / disparity;
      }
      else if (mode == Depth::CONTINUOUS)
        z += gauss (rng);
      const Eigen::Vector3d world = rotation * (z * ray) + origin;
      grid.points[v * grid.width + u] = world.cast<float> ().cast<double> ();
    }
  return grid;
}

const Eigen::Vector3d kOrigin (0.4, -0.5, 0.9);
const Eigen::Matrix3d kRotation = Eigen::AngleAxisd (2.3, Eigen::Vector3d (0.3, 0.8, -0.5).normalized ()).toRotationMatrix ();
constexpr double kMaxStep = 0.05; // no depth jump test needed beyond the wall's edge
} // namespace

TEST (DepthQuantisation, DetectsDisparityStepsAndTheirModel)
{
  const OrganizedPoints grid = twoPlanes (Depth::QUANTISED, kOrigin, kRotation);
  const DepthQuantisation q = estimateDepthQuantisation (grid, kMaxStep);
  EXPECT_TRUE (q.quantised);
  EXPECT_GT (q.equal_fraction, 0.3);
  const double c = kDisparityStep / (kFocal * kBaseline);
  EXPECT_NEAR (q.coefficient, c, 0.03 * c);
  EXPECT_DOUBLE_EQ (q.step, q.coefficient * q.median_depth * q.median_depth);
  EXPECT_GT (q.median_depth, 0.9);
  EXPECT_LT (q.median_depth, 1.3);
}

TEST (DepthQuantisation, DepthIsMeasuredAlongTheSensorAxis)
{
  // The same quantised image with the pose unknown (origin 0, axis +z): world depths are not the sensor's, the
  // equal-depth pairs disappear and nothing is detected.
  OrganizedPoints grid = twoPlanes (Depth::QUANTISED, kOrigin, kRotation);
  grid.sensor_origin = Eigen::Vector3d::Zero ();
  grid.sensor_axis = Eigen::Vector3d::UnitZ ();
  EXPECT_FALSE (estimateDepthQuantisation (grid, kMaxStep).quantised);
}

TEST (DepthQuantisation, ContinuousNoiseIsNotQuantised)
{
  const DepthQuantisation q = estimateDepthQuantisation (twoPlanes (Depth::CONTINUOUS, kOrigin, kRotation), kMaxStep);
  EXPECT_FALSE (q.quantised);
  EXPECT_LT (q.equal_fraction, 0.05);
  EXPECT_EQ (q.step, 0.0);
}

TEST (DepthQuantisation, ExactFrontoParallelPlaneIsNotQuantised)
{
  // Noiseless: the wall's neighbours have equal depth (a third of the pairs), but the slanted plane's depth
  // differences are continuous, with no gap above zero.
  const DepthQuantisation q = estimateDepthQuantisation (twoPlanes (Depth::EXACT, kOrigin, kRotation), kMaxStep);
  EXPECT_GT (q.equal_fraction, 0.3);
  EXPECT_FALSE (q.quantised);
}

TEST (DepthQuantisation, ThresholdIsAtLeastTheStepFloorOnQuantisedDepth)
{
  const std::vector<std::shared_ptr<const PartModelFamily>> families = {std::make_shared<PlaneFamily> ()};
  RecoverAndSelectParameters p;
  RecoverAndSelectResult quantised, continuous;
  std::string error;
  const OrganizedPoints q_grid = twoPlanes (Depth::QUANTISED, kOrigin, kRotation);
  ASSERT_TRUE (recoverAndSelect (q_grid, families, p, quantised, error)) << error;
  const DepthQuantisation q = estimateDepthQuantisation (q_grid, kMaxStep);
  EXPECT_NEAR (quantised.depth_step, q.step, 1e-12);
  EXPECT_GT (quantised.depth_step, 0.0);
  EXPECT_GT (p.depth_step_noise_factor * quantised.depth_step, quantised.noise); // the floor is what counts here
  EXPECT_DOUBLE_EQ (quantised.effective_noise, p.depth_step_noise_factor * quantised.depth_step);
  EXPECT_DOUBLE_EQ (quantised.distance_threshold, p.threshold_noise_factor * quantised.effective_noise);
  EXPECT_DOUBLE_EQ (quantised.max_rms_error, p.rms_noise_factor * quantised.effective_noise);

  // Continuous noise: the threshold is 5 x the noise, as without the detection.
  ASSERT_TRUE (recoverAndSelect (twoPlanes (Depth::CONTINUOUS, kOrigin, kRotation), families, p, continuous, error))
      << error;
  EXPECT_EQ (continuous.depth_step, 0.0);
  EXPECT_DOUBLE_EQ (continuous.effective_noise, continuous.noise);
  EXPECT_DOUBLE_EQ (continuous.distance_threshold, p.threshold_noise_factor * continuous.noise);

  // The floor off: the local noise alone.
  p.depth_step_noise_factor = 0.0;
  RecoverAndSelectResult off;
  ASSERT_TRUE (recoverAndSelect (q_grid, families, p, off, error)) << error;
  EXPECT_NEAR (off.depth_step, q.step, 1e-12); // still detected and reported
  EXPECT_DOUBLE_EQ (off.distance_threshold, p.threshold_noise_factor * off.noise);
  EXPECT_LT (off.distance_threshold, quantised.distance_threshold);

  p.depth_step_noise_factor = -1.0;
  EXPECT_FALSE (recoverAndSelect (q_grid, families, p, off, error));
}

namespace
{
/** A 160 x 120 quantised range image, in the sensor's frame, of a plane slanted across the view at about \a depth
  * (Z = depth + 0.8 X): its depth runs over some 25 disparity steps, each a flat terrace. A block of pixels is
  * invalid (NaN in a cloud). */
OrganizedPoints
farSlantedPlane (double depth)
{
  OrganizedPoints grid;
  grid.width = 160;
  grid.height = 120;
  grid.points.assign (160 * 120, Eigen::Vector3d::Zero ());
  grid.valid.assign (160 * 120, 1);
  for (int v = 0; v < grid.height; ++v)
    for (int u = 0; u < grid.width; ++u)
    {
      const std::size_t i = static_cast<std::size_t> (v) * grid.width + u;
      if (u >= 20 && u < 30 && v >= 50 && v < 60)
      {
        grid.valid[i] = 0;
        continue;
      }
      const Eigen::Vector3d ray ((u - 80) / kFocal, (v - 60) / kFocal, 1.0);
      double z = depth / (1.0 - 0.8 * ray.x ());
      const double disparity = std::round (kFocal * kBaseline / z / kDisparityStep) * kDisparityStep;
      z = kFocal * kBaseline / disparity;
      grid.points[i] = (z * ray).cast<float> ().cast<double> ();
    }
  return grid;
}

/** RMS distance of the valid points at least \a margin pixels from the border to the plane Z = depth + 0.8 X. */
double
rmsToSlantedPlane (const OrganizedPoints &grid, double depth, int margin)
{
  double sum = 0.0;
  int count = 0;
  const Eigen::Vector3d normal = Eigen::Vector3d (-0.8, 0.0, 1.0).normalized ();
  for (int v = margin; v < grid.height - margin; ++v)
    for (int u = margin; u < grid.width - margin; ++u)
    {
      const std::size_t i = static_cast<std::size_t> (v) * grid.width + u;
      if (!grid.valid[i])
        continue;
      const double d = normal.dot (grid.points[i]) - depth * normal.z ();
      sum += d * d;
      ++count;
    }
  return std::sqrt (sum / std::max (count, 1));
}
} // namespace

TEST (DepthQuantisation, SmoothingRestoresTheSurfaceBetweenTheTerraces)
{
  const OrganizedPoints raw = farSlantedPlane (3.0);
  const DepthQuantisation q = estimateDepthQuantisation (raw, 0.1);
  ASSERT_TRUE (q.quantised);
  EXPECT_GT (q.step, 0.02); // about 2.9 cm at 3 m: coarser than a 1 cm threshold
  OrganizedPoints smoothed = raw;
  const std::size_t moved = smoothQuantisedDepth (smoothed, q.coefficient, 3, 1.0);
  EXPECT_GT (moved, raw.points.size () / 2);
  const double before = rmsToSlantedPlane (raw, 3.0, 4), after = rmsToSlantedPlane (smoothed, 3.0, 4);
  std::printf ("RMS distance to the plane: quantised %.4f, smoothed %.4f (step %.4f)\n", before, after, q.step);
  EXPECT_GT (before, 0.2 * q.step);  // rounding to steps: about step / sqrt(12) along the depth
  // The terraces are about 6 pixels wide here (0.8 x 5.7 mm of depth a pixel against a 2.9 cm step), as wide as the
  // window: the smoothing halves the error (measured 0.0064 -> 0.0032).
  EXPECT_LT (after, 0.6 * before);
  for (std::size_t i = 0; i < raw.points.size (); ++i)
  {
    ASSERT_EQ (smoothed.valid[i], raw.valid[i]);
    if (!raw.valid[i])
    {
      EXPECT_EQ (smoothed.points[i], raw.points[i]); // invalid pixels untouched
      continue;
    }
    // Every point moves along its own ray from the sensor, by less than a step.
    const Eigen::Vector3d a = raw.points[i], b = smoothed.points[i];
    EXPECT_LT (a.normalized ().cross (b.normalized ()).norm (), 1e-9);
    EXPECT_LT ((a - b).norm (), q.step);
  }
  // Deterministic, and nothing done without a step model or with bad parameters.
  OrganizedPoints again = raw;
  smoothQuantisedDepth (again, q.coefficient, 3, 1.0);
  EXPECT_EQ (again.points, smoothed.points);
  for (const auto &[c, radius, sigma] : {std::make_tuple (0.0, 3, 1.0), std::make_tuple (q.coefficient, 0, 1.0),
                                          std::make_tuple (q.coefficient, 3, 0.0),
                                          std::make_tuple (std::nan (""), 3, 1.0)})
  {
    OrganizedPoints untouched = raw;
    EXPECT_EQ (smoothQuantisedDepth (untouched, c, radius, sigma), 0u);
    EXPECT_EQ (untouched.points, raw.points);
  }
}

TEST (DepthQuantisation, SmoothingKeepsDepthJumps)
{
  // The two planes at about 1 m: the wall (1.2 m, fronto-parallel: one terrace) lies some 50 steps behind the
  // slanted plane's edge; its points next to the edge must not be pulled towards it.
  const OrganizedPoints raw = twoPlanes (Depth::QUANTISED, Eigen::Vector3d::Zero (), Eigen::Matrix3d::Identity ());
  const DepthQuantisation q = estimateDepthQuantisation (raw, kMaxStep);
  ASSERT_TRUE (q.quantised);
  OrganizedPoints smoothed = raw;
  smoothQuantisedDepth (smoothed, q.coefficient, 3, 1.0);
  double largest = 0.0, slanted = 0.0;
  for (int v = 0; v < raw.height; ++v)
    for (int u = 100; u < raw.width; ++u)
    {
      const std::size_t i = static_cast<std::size_t> (v) * raw.width + u;
      const double moved = std::abs (smoothed.points[i].z () - raw.points[i].z ());
      if (u >= 107)
        largest = std::max (largest, moved);
      else
        slanted = std::max (slanted, moved);
    }
  EXPECT_LT (largest, 1e-9);
  // The slanted plane's pixels next to the edge are smoothed among themselves, not pulled towards the wall.
  EXPECT_GT (slanted, 0.0);
  EXPECT_LT (slanted, q.step);
}

TEST (DepthQuantisation, SmoothedFarSlantedPlaneIsOnePart)
{
  // At 3 m with a 1 cm threshold the terraces are separate planes; smoothed first, the plane is one part. On a
  // cloud whose depth is not quantised the option changes nothing.
  const std::vector<std::shared_ptr<const PartModelFamily>> families = {std::make_shared<PlaneFamily> ()};
  const OrganizedPoints grid = farSlantedPlane (3.0);
  RecoverAndSelectParameters p;
  p.distance_threshold = 0.01;
  std::string error;
  auto largestShare = [] (const RecoverAndSelectResult &r) {
    std::size_t largest = 0, valid = 0;
    for (const RecoveredPart &part : r.parts)
      largest = std::max (largest, part.indices.size ());
    for (std::uint32_t l : r.labels)
      valid += l != 0;
    return static_cast<double> (largest) / std::max<std::size_t> (valid, 1);
  };
  RecoverAndSelectResult plain, smoothed;
  ASSERT_TRUE (recoverAndSelect (grid, families, p, plain, error)) << error;
  p.smooth_radius = 3;
  ASSERT_TRUE (recoverAndSelect (grid, families, p, smoothed, error)) << error;
  std::printf ("far slanted plane: %zu parts (largest %.2f) without smoothing, %zu (%.2f) with, %zu points moved\n",
               plain.parts.size (), largestShare (plain), smoothed.parts.size (), largestShare (smoothed),
               smoothed.smoothed_points);
  EXPECT_EQ (plain.smoothed_points, 0u);
  EXPECT_GT (smoothed.smoothed_points, 0u);
  EXPECT_GT (plain.parts.size (), 5u);
  EXPECT_LT (largestShare (plain), 0.3);
  EXPECT_GT (largestShare (smoothed), 0.9);

  const OrganizedPoints continuous = twoPlanes (Depth::CONTINUOUS, kOrigin, kRotation);
  RecoverAndSelectResult on, off;
  p.distance_threshold = 0.0;
  ASSERT_TRUE (recoverAndSelect (continuous, families, p, on, error)) << error;
  p.smooth_radius = 0;
  ASSERT_TRUE (recoverAndSelect (continuous, families, p, off, error)) << error;
  EXPECT_EQ (on.smoothed_points, 0u);
  EXPECT_EQ (on.labels, off.labels);
  EXPECT_EQ (on.distance_threshold, off.distance_threshold);
}

TEST (DepthQuantisation, SmoothingParametersAreChecked)
{
  const std::vector<std::shared_ptr<const PartModelFamily>> families = {std::make_shared<PlaneFamily> ()};
  const OrganizedPoints grid = farSlantedPlane (3.0);
  RecoverAndSelectResult r;
  std::string error;
  for (const auto &[radius, sigma] : {std::make_pair (-1, 1.0), std::make_pair (51, 1.0), std::make_pair (3, 0.0),
                                      std::make_pair (3, std::nan ("")), std::make_pair (3, -2.0)})
  {
    RecoverAndSelectParameters p;
    p.smooth_radius = radius;
    p.smooth_range_sigma = sigma;
    error.clear ();
    EXPECT_FALSE (recoverAndSelect (grid, families, p, r, error));
    EXPECT_NE (error.find ("smooth"), std::string::npos) << error;
  }
}
