/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/superquadric/fitting/depth_prior.h>
#include <pcl/superquadric/segmentation/depth_quantisation.h>
#include <pcl/superquadric/common/euler_zyz.h>
#include <pcl/superquadric/segmentation/part_model_families.h>
#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/segmentation/recover_and_select.h>
#include <pcl/superquadric/simulation/scene_description.h>
#include <pcl/superquadric/fitting/superquadric_fitting.h>

#include "scene_rendering.h"
#include "synthetic_clouds.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

using namespace pcl::superquadric;
using namespace pcl::superquadric::test;

namespace
{
/** A cylinder-like superquadric of radius 0.05 and half length 0.2 lying across the view (its axis along x; its
  * local x axis along -z), 2 m in front of a sensor at the origin looking along +z. */
Superquadric
limb ()
{
  return Superquadric (Eigen::Vector3d (0.05, 0.05, 0.2), 0.3, 1.0, Eigen::Vector3d (0.0, 0.0, 2.0),
                       rotationFromEulerZYZ (Eigen::Vector3d (0.0, M_PI / 2.0, 0.0)));
}
} // namespace

TEST (DepthPrior, CapOfALimbSeenFromTheSideIsAboutItsRadius)
{
  const Superquadric truth = limb ();
  const Eigen::Vector3d sensor = Eigen::Vector3d::Zero ();
  const Eigen::Matrix3Xd points = oneSidedSurface (truth, 1500, 0.0, truth.getTranslation () - sensor, 3);
  const DepthPrior prior (points, sensor, 1.25, 1.0);
  ASSERT_TRUE (prior.active ());
  EXPECT_NEAR (prior.direction ().dot (Eigen::Vector3d::UnitZ ()), 1.0, 0.01);
  // Across the view the points span the radius (0.05) and the half length; the points' own depth is the radius.
  EXPECT_NEAR (prior.cap (), 1.25 * 0.05, 0.006);
  // The true solid's half depth is its radius: no cost.
  EXPECT_NEAR (prior.halfDepth (truth), 0.05, 1e-4); // the centroid lies a little off the axis
  EXPECT_EQ (prior.residual (truth, 1500.0), 0.0);
  // Four times as deep: the excess costs sqrt (w N) x excess.
  Superquadric deep = truth;
  deep.setSize (Eigen::Vector3d (0.2, 0.05, 0.2));
  const double half_depth = prior.halfDepth (deep);
  EXPECT_NEAR (half_depth, 0.2, 1e-3);
  EXPECT_NEAR (prior.residual (deep, 100.0), 10.0 * (half_depth - prior.cap ()), 1e-12);
}

TEST (DepthPrior, SurfaceThatRecedesAllowsItsOwnDepth)
{
  // A long box seen end-on along its length: the points (its near end and its flanks) recede 0.3 along the line of
  // sight, far beyond 1.25 times the 0.05 half width; the cap is the points' own extent.
  const Superquadric box (Eigen::Vector3d (0.05, 0.05, 0.3), 0.1, 0.1, Eigen::Vector3d (0.0, 0.0, 2.0),
                          rotationFromEulerZYZ (Eigen::Vector3d (0.0, 0.3, 0.0)));
  const Eigen::Matrix3Xd points = oneSidedSurface (box, 3000, 0.0, box.getTranslation (), 5);
  const DepthPrior prior (points, Eigen::Vector3d::Zero (), 1.25, 1.0);
  ASSERT_TRUE (prior.active ());
  EXPECT_GT (prior.cap (), 0.3);
  EXPECT_EQ (prior.residual (box, 3000.0), 0.0);
}

TEST (DepthPrior, GradientMatchesFiniteDifferences)
{
  const Superquadric truth = limb ();
  const Eigen::Matrix3Xd points = oneSidedSurface (truth, 800, 0.0, truth.getTranslation (), 7);
  const DepthPrior prior (points, Eigen::Vector3d::Zero (), 1.25, 0.7);
  Superquadric model (Eigen::Vector3d (0.06, 0.17, 0.21), 0.4, 0.9, Eigen::Vector3d (0.1, 0.01, 2.05),
                      rotationFromEulerZYZ (Eigen::Vector3d (0.2, 1.3, -0.4)));
  Superquadric::ParameterVector gradient;
  const double r = prior.residual (model, 800.0, &gradient);
  ASSERT_GT (r, 0.0);
  const double h = 1e-7;
  for (int k = 0; k < 3; ++k)
  {
    Superquadric moved = model;
    Eigen::Vector3d size = model.getSize ();
    size[k] += h;
    moved.setSize (size);
    EXPECT_NEAR ((prior.residual (moved, 800.0) - r) / h, gradient[k], 1e-4 * std::max (1.0, std::abs (gradient[k])));
  }
  for (int k = 0; k < 3; ++k)
  {
    Eigen::Vector3d w = Eigen::Vector3d::Zero ();
    w[k] = h;
    Superquadric moved = model;
    moved.setRotation (model.getRotation () * Eigen::AngleAxisd (h, Eigen::Vector3d::Unit (k)).toRotationMatrix ());
    EXPECT_NEAR ((prior.residual (moved, 800.0) - r) / h, gradient[8 + k],
                 1e-4 * std::max (1.0, std::abs (gradient[8 + k])));
  }
  // Shape and translation do not enter.
  for (int k = 3; k < 8; ++k)
    EXPECT_EQ (gradient[k], 0.0);
}

TEST (DepthPrior, InactiveWithoutAViewOrAWeight)
{
  const Superquadric truth = limb ();
  const Eigen::Matrix3Xd points = oneSidedSurface (truth, 500, 0.0, truth.getTranslation (), 9);
  EXPECT_FALSE (DepthPrior (points, points.rowwise ().mean (), 1.25, 1.0).active ()); // sensor at the centroid
  EXPECT_FALSE (DepthPrior (points, Eigen::Vector3d::Zero (), 1.25, 0.0).active ());
  EXPECT_FALSE (DepthPrior (points, Eigen::Vector3d::Zero (), 0.0, 1.0).active ());
  EXPECT_FALSE (DepthPrior (points.leftCols (2), Eigen::Vector3d::Zero (), 1.25, 1.0).active ());
  Eigen::Matrix3Xd bad = points;
  bad (0, 3) = std::nan ("");
  EXPECT_FALSE (DepthPrior (bad, Eigen::Vector3d::Zero (), 1.25, 1.0).active ());
  EXPECT_FALSE (DepthPrior (points, Eigen::Vector3d (std::nan (""), 0.0, 0.0), 1.25, 1.0).active ());
  EXPECT_EQ (DepthPrior ().residual (truth, 100.0), 0.0);
}

TEST (DepthPrior, FitOptionsAreValidated)
{
  const Superquadric truth = limb ();
  const Eigen::Matrix3Xd points = oneSidedSurface (truth, 500, 0.0005, truth.getTranslation (), 11);
  FitOptions options = SuperquadricFitter ().getOptions ();
  options.cost = FitCost::APPROXIMATE_DISTANCE;
  options.depth_prior_weight = -1.0;
  FitResult result = SuperquadricFitter (options).fit (points);
  EXPECT_FALSE (result.success);
  EXPECT_NE (result.message.find ("depth_prior"), std::string::npos) << result.message;
  options.depth_prior_weight = 1.0;
  options.depth_prior_ratio = 0.0;
  EXPECT_FALSE (SuperquadricFitter (options).fit (points).success);
  options.depth_prior_ratio = 1.25;
  SuperquadricFitter blind (options);
  blind.setViewPoint (Eigen::Vector3d (std::nan (""), 0.0, 0.0));
  result = blind.fit (points);
  EXPECT_FALSE (result.success);
  EXPECT_NE (result.message.find ("view point"), std::string::npos) << result.message;
}

TEST (DepthPrior, KeepsTheBodyPartsOfAKinectPersonAboutAsDeepAsTheyAre)
{
  // The bundled Kinect-range person (data/scenes/person_kinect.json: 3.3 m away, depth steps of about 2.5 cm there),
  // its quantised depth smoothed as the segmenter does; each body part's own pixels fitted as the segmenter's
  // final fit does (SuperquadricFamily::refine from a first fit), seen from the sensor, with and without the prior.
  const ScanResult scan = renderSceneFile (sourceDir () + "/data/scenes/person_kinect.json");
  ASSERT_GT (scan.cloud.size (), 0u);
  OrganizedPoints grid = organizedPoints (scan);
  const DepthQuantisation quantisation = estimateDepthQuantisation (grid, 0.05);
  ASSERT_TRUE (quantisation.quantised);
  smoothQuantisedDepth (grid, quantisation.coefficient);

  SuperquadricFamily with_prior, without_prior;
  without_prior.setDepthPriorWeight (0.0);
  std::vector<double> depth[2];
  int too_deep[2] = {0, 0};
  for (const SuperquadricPart &part : scan.parts)
  {
    std::vector<Eigen::Vector3d> own;
    for (std::size_t i = 0; i < scan.cloud.size (); ++i)
      if (grid.valid[i] && scan.cloud[i].label == part.label)
        own.push_back (grid.points[i]);
    if (own.size () < 100 || part.model.getSize ().minCoeff () <= 0.0)
      continue; // hidden, or the floor
    Eigen::Matrix3Xd points (3, own.size ());
    for (std::size_t i = 0; i < own.size (); ++i)
      points.col (i) = own[i];
    const DepthPrior sight (points, grid.sensor_origin, 1.0, 1.0);
    const auto first = with_prior.fit (points, nullptr);
    ASSERT_TRUE (first);
    for (int p = 0; p < 2; ++p)
    {
      const auto final_fit = (p ? with_prior : without_prior).refine (points, *first, grid.sensor_origin);
      ASSERT_TRUE (final_fit);
      const double ratio = sight.halfDepth (final_fit->toPart ().model) / sight.halfDepth (part.model);
      depth[p].push_back (ratio);
      too_deep[p] += ratio > 1.5;
    }
  }
  ASSERT_GE (depth[0].size (), 6u);
  auto median = [] (std::vector<double> v) {
    std::sort (v.begin (), v.end ());
    return v[v.size () / 2];
  };
  std::cout << "  " << depth[0].size () << " body parts, half depth / true: median " << median (depth[0])
            << " without the prior, " << median (depth[1]) << " with it; more than 1.5 times: " << too_deep[0]
            << " and " << too_deep[1] << "\n";
  // Measured: median 1.79 without, 1.33 with (about the ratio 1.25 of a round cross-section's cap); 5 and 1.
  EXPECT_LT (too_deep[1], too_deep[0]);
  EXPECT_LE (median (depth[1]), 1.5);
  EXPECT_LT (median (depth[1]), median (depth[0]) - 0.2);
}

TEST (DepthPrior, FitterPaysForTheExcessAndReportsIt)
{
  // The front face of a box seen straight on (a 0.2 x 0.3 m rectangle 2 m away, 1 mm noise) says nothing about the
  // box's depth. Fitted as the segmenter's final fit does (restarts, the smallest of equally good ones) from a start
  // 0.4 m deep, it comes out 0.12 m deep. A prior with the ratio 0.5 caps it at half the face's smaller half extent
  // (0.05 m), so it binds: the fit ends near the cap, about as close to the points, and the reported cost is the
  // squared distances plus the prior's term as DepthPrior computes it.
  std::mt19937 rng (17);
  std::uniform_real_distribution<double> ux (-0.1, 0.1), uy (-0.15, 0.15);
  std::normal_distribution<double> noise (0.0, 0.001);
  Eigen::Matrix3Xd points (3, 1500);
  for (Eigen::Index i = 0; i < points.cols (); ++i)
    points.col (i) = Eigen::Vector3d (ux (rng), uy (rng), 2.0 + noise (rng));
  const Superquadric deep (Eigen::Vector3d (0.1, 0.15, 0.4), 0.2, 0.2, Eigen::Vector3d (0.0, 0.0, 2.4),
                           Eigen::Matrix3d::Identity ());
  FitOptions options = SuperquadricFamily::finalFitOptions ();
  options.depth_prior_ratio = 0.5;
  const DepthPrior prior (points, Eigen::Vector3d::Zero (), options.depth_prior_ratio, 1.0);
  ASSERT_TRUE (prior.active ());
  EXPECT_NEAR (prior.cap (), 0.5 * 0.1, 0.003);

  const FitResult without = SuperquadricFitter (options).fitWithRestarts (points, deep);
  options.depth_prior_weight = 1.0;
  const FitResult with_prior = SuperquadricFitter (options).fitWithRestarts (points, deep);
  ASSERT_TRUE (without.success && with_prior.success) << without.message << with_prior.message;
  std::cout << "  half depth: " << prior.halfDepth (without.model) << " without the prior, "
            << prior.halfDepth (with_prior.model) << " with it (cap " << prior.cap () << "); RMS "
            << without.rms_distance << " and " << with_prior.rms_distance << "\n";
  EXPECT_GT (prior.halfDepth (without.model), 1.5 * prior.cap ());
  EXPECT_LE (prior.halfDepth (with_prior.model), prior.cap () * 1.1);
  EXPECT_LT (with_prior.rms_distance, 2.0 * without.rms_distance); // the depth is not bought with a bad fit

  double distances = 0.0;
  for (Eigen::Index i = 0; i < points.cols (); ++i)
    distances += std::pow (with_prior.model.approximateDistance (points.col (i)), 2);
  const double term = std::pow (prior.residual (with_prior.model, static_cast<double> (points.cols ())), 2);
  EXPECT_NEAR (with_prior.cost, distances + term, 1e-6 * (distances + term));
}

TEST (DepthPrior, WithinCapKeepsTheFacingSide)
{
  // A start too deep is shortened along the line of sight and moved towards the sensor by what it lost.
  const Superquadric truth = limb ();
  const Eigen::Matrix3Xd points = oneSidedSurface (truth, 1000, 0.0, truth.getTranslation (), 19);
  const DepthPrior prior (points, Eigen::Vector3d::Zero (), 1.25, 1.0);
  Superquadric deep = truth;
  deep.setSize (Eigen::Vector3d (0.2, 0.05, 0.2)); // local x is along the line of sight
  deep.setTranslation (truth.getTranslation () + Eigen::Vector3d (0.0, 0.0, 0.15));
  const Superquadric start = prior.withinCap (deep, 1e-3);
  EXPECT_NEAR (prior.halfDepth (start), prior.cap (), 1e-9);
  const double front_before = deep.getTranslation ().dot (prior.direction ()) - prior.halfDepth (deep);
  const double front_after = start.getTranslation ().dot (prior.direction ()) - prior.halfDepth (start);
  EXPECT_NEAR (front_after, front_before, 1e-9);
  EXPECT_EQ (start.getSize ()[1], 0.05); // the axes across the line of sight are kept
  EXPECT_EQ (start.getSize ()[2], 0.2);
  // Within the cap already, or an inactive prior: unchanged.
  EXPECT_EQ (prior.withinCap (truth, 1e-3).getSize (), truth.getSize ());
  EXPECT_EQ (DepthPrior ().withinCap (deep, 1e-3).getSize (), deep.getSize ());
}
