/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/depth_quantisation.h>
#include <pcl/superquadric/part_model_families.h>
#include <pcl/superquadric/recover_and_select.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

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
  EXPECT_EQ (off.depth_step, 0.0);
  EXPECT_DOUBLE_EQ (off.distance_threshold, p.threshold_noise_factor * off.noise);
  EXPECT_LT (off.distance_threshold, quantised.distance_threshold);

  p.depth_step_noise_factor = -1.0;
  EXPECT_FALSE (recoverAndSelect (q_grid, families, p, off, error));
}
