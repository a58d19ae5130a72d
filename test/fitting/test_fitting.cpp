/*
 * Superquadric recovery: analytic derivatives, accuracy on synthetic clouds (noise, outliers, one-sided views),
 * warm start, pose-only refit, and degenerate input.
 */
#include <pcl/superquadric/fitting/depth_prior.h>
#include <pcl/superquadric/fitting/superquadric_fitting.h>
#include <pcl/superquadric/segmentation/part_model_families.h>
#include <pcl/superquadric/common/surface_sampling.h>

#include "scene_rendering.h"
#include "synthetic_clouds.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>

#include <random>
#include <utility>
#include <vector>

using namespace pcl::superquadric;
using namespace pcl::superquadric::test;

namespace
{
const Eigen::Vector3d kSize (1.0, 0.6, 1.5);
constexpr double kE1 = 0.5;
constexpr double kE2 = 1.2;
constexpr int kPoses = 20;

/** The poses the accuracy tests run: all 20, or the first 5 under the sanitizers (scripts/sanitize.sh sets
  * PCL_SQ_SANITIZED), where the O(n^2) Chamfer distances of the checks take some 100 s per test. */
int
posesToRun ()
{
  static const int n = std::getenv ("PCL_SQ_SANITIZED") ? 5 : kPoses;
  return n;
}

/** A bar of "at least \a of_20 of 20 poses" scaled to posesToRun () (rounded up). */
int
atLeast (int of_20)
{
  return (of_20 * posesToRun () + kPoses - 1) / kPoses;
}

/** A bar of "at most \a of_20 of 20 poses" scaled to posesToRun () (rounded down). */
int
atMost (int of_20)
{
  return of_20 * posesToRun () / kPoses;
}

Superquadric
truthForPose (int k, std::mt19937 &rng)
{
  return Superquadric (kSize, kE1, kE2, Eigen::Vector3d (0.3 * k, -1.0, 2.0), randomRotation (rng));
}

enum class Scenario
{
  NOISE,
  ONE_SIDED
};

/** Number of poses (of 20) whose fitted surface is within factor x the Chamfer floor. */
int
posesWithin (double sigma, double outliers, Scenario scenario, bool robust, double factor)
{
  std::mt19937 rng (42);
  int good = 0;
  for (int k = 0; k < posesToRun (); ++k)
  {
    const Superquadric truth = truthForPose (k, rng);
    Eigen::Matrix3Xd points = scenario == Scenario::ONE_SIDED
                                  ? oneSidedSurface (truth, 2000, sigma, randomRotation (rng).col (0), 100 + k)
                                  : noisySurface (truth, 2000, sigma, 100 + k);
    if (outliers > 0.0)
      points = withOutliers (points, outliers, 1.5, 7 + k);
    FitOptions options;
    options.robust = robust;
    const FitResult fit = SuperquadricFitter (options).fit (points);
    EXPECT_TRUE (fit.success);
    const double floor = surfaceChamfer (truth, truth, 2000, 555 + k);
    const double error = surfaceChamfer (fit.model, truth, 2000, 555 + k);
    if (error <= factor * floor)
      ++good;
    else
      std::cout << "  pose " << k << ": chamfer " << error << " = " << error / floor << " x floor\n";
  }
  return good;
}
/** The finite points of a scan whose ground-truth label is one of \a labels. */
Eigen::Matrix3Xd
labelledPoints (const ScanResult &scan, const std::vector<std::uint32_t> &labels)
{
  std::vector<Eigen::Vector3d> pts;
  for (const auto &p : scan.cloud)
    if (std::isfinite (p.z) && std::find (labels.begin (), labels.end (), p.label) != labels.end ())
      pts.emplace_back (p.x, p.y, p.z);
  Eigen::Matrix3Xd points (3, pts.size ());
  for (std::size_t i = 0; i < pts.size (); ++i)
    points.col (i) = pts[i];
  return points;
}
} // namespace

class DerivativeTest : public ::testing::TestWithParam<FitCost>
{};

TEST_P (DerivativeTest, AnalyticMatchesFiniteDifferences)
{
  std::mt19937 rng (3);
  std::uniform_real_distribution<double> u (-2.0, 2.0);
  for (double e1 : {0.3, 1.0, 1.6})
    for (double e2 : {0.4, 1.0, 1.7})
    {
      const Superquadric sq (Eigen::Vector3d (1.0, 0.7, 1.3), e1, e2, Eigen::Vector3d (0.1, 0.2, -0.3),
                             randomRotation (rng));
      for (int k = 0; k < 20; ++k)
      {
        const Eigen::Vector3d p (u (rng), u (rng), u (rng));
        Eigen::Matrix<double, 11, 1> g, unused;
        pointResidual (p, sq, GetParam (), g);
        for (int j = 0; j < 11; ++j)
        {
          const double h = 1e-6;
          auto shifted = [&] (double delta) {
            Superquadric s = sq;
            if (j < 3)
            {
              Eigen::Vector3d a = s.getSize ();
              a[j] += delta;
              s.setSize (a);
            }
            else if (j == 3)
              s.setShape (s.getEpsilon1 () + delta, s.getEpsilon2 ());
            else if (j == 4)
              s.setShape (s.getEpsilon1 (), s.getEpsilon2 () + delta);
            else if (j < 8)
            {
              Eigen::Vector3d t = s.getTranslation ();
              t[j - 5] += delta;
              s.setTranslation (t);
            }
            else
              s.setRotation (s.getRotation () *
                             Eigen::AngleAxisd (delta, Eigen::Vector3d::Unit (j - 8)).toRotationMatrix ());
            return pointResidual (p, s, GetParam (), unused);
          };
          const double numeric = (shifted (h) - shifted (-h)) / (2.0 * h);
          EXPECT_NEAR (g[j], numeric, 1e-4 * std::max (1.0, std::abs (numeric)))
              << "parameter " << j << " e=" << e1 << "," << e2 << " p=" << p.transpose ();
        }
      }
    }
}

INSTANTIATE_TEST_SUITE_P (SmoothCosts, DerivativeTest,
                          ::testing::Values (FitCost::SOLINA_BAJCSY, FitCost::RADIAL_DISTANCE));

TEST (ApproximateDistanceCost, ResidualIsTheSuperquadricsApproximateDistance)
{
  std::mt19937 rng (5);
  std::uniform_real_distribution<double> u (-3.0, 3.0);
  for (const auto &e : std::vector<std::pair<double, double>> {{0.1, 0.1}, {0.5, 1.2}, {1.0, 1.0}, {1.7, 0.4}})
  {
    const Superquadric sq (Eigen::Vector3d (1.0, 0.7, 2.5), e.first, e.second, Eigen::Vector3d (0.1, 0.2, -0.3),
                           randomRotation (rng));
    for (int k = 0; k < 200; ++k)
    {
      const Eigen::Vector3d p = sq.getTranslation () + Eigen::Vector3d (u (rng), u (rng), u (rng));
      Eigen::Matrix<double, 11, 1> g;
      const double expected = sq.signedApproximateDistance (p);
      EXPECT_NEAR (pointResidual (p, sq, FitCost::APPROXIMATE_DISTANCE, g), expected,
                   1e-9 * std::max (1.0, std::abs (expected)));
    }
  }
}

TEST (ApproximateDistanceCost, GradientIsExactOnTheSurface)
{
  // The Gauss-Newton gradient leaves out the derivative of the cosine, which multiplies the residual: on the
  // surface, where the fit ends, it is the exact derivative.
  std::mt19937 rng (8);
  for (const auto &e : std::vector<std::pair<double, double>> {{0.3, 0.4}, {0.6, 1.0}, {1.0, 1.7}})
  {
    const Superquadric sq (Eigen::Vector3d (1.0, 0.7, 2.5), e.first, e.second, Eigen::Vector3d (0.1, 0.2, -0.3),
                           randomRotation (rng));
    for (const SurfaceSample &s : sampleSurfaceUniform (sq, 30, 9))
    {
      Eigen::Matrix<double, 11, 1> g, unused;
      pointResidual (s.point, sq, FitCost::APPROXIMATE_DISTANCE, g);
      const Superquadric::ParameterVector base = sq.toParameters ();
      for (int j = 0; j < 5; ++j) // sizes and exponents (the pose derivatives share the radial code path)
      {
        const double h = 1e-6;
        auto shifted = [&] (double delta) {
          Superquadric::ParameterVector q = base;
          q[j] += delta;
          return pointResidual (s.point, Superquadric::fromParameters (q), FitCost::APPROXIMATE_DISTANCE, unused);
        };
        const double numeric = (shifted (h) - shifted (-h)) / (2.0 * h);
        EXPECT_NEAR (g[j], numeric, 1e-4 * std::max (1.0, std::abs (numeric)))
            << "parameter " << j << " e=" << e.first << "," << e.second;
      }
    }
  }
}

TEST (FittingAccuracy, OneSidedScannedCylindersKeepTheirDepth)
{
  // An upright cylinder (6, 6, 30) and one lying on the table (6, 6, 18), scanned from one side (the simple set's
  // first view, noise 0.2 mm). The Solina-Bajcsy cost weights each point by the inverse of the semi-axis along its
  // normal, so it makes a visible half-cylinder deep along the line of sight (12 and 24 instead of 6); the
  // approximate Euclidean distance (the segmenter's cost) keeps it much closer to round (6.1 and 8.9).
  const char *scene = R"({"format": "pcl_superquadric.scene", "version": 1, "units": "mm", "seed": 5004,
    "noise": {"range_sigma": 0.2},
    "objects": [{"model": "h_object.json", "pose": {"euler_zyz_deg": [20, 0, 0], "t": [0, 0, 30]}}],
    "superquadrics": [{"a": [6, 6, 18], "e": [0.1, 1.0], "euler_zyz_deg": [60, 90, 0], "t": [-50, -50, 6]}],
    "planes": [{"normal": [0, 0, 1], "point": [0, 0, 0]}],
    "sensor": {"width": 450, "height": 450, "fov_deg": 30, "look_at": [0, 0, 40],
               "position": [212.132, -367.423, 464.264], "up": [0, 0, 1]}})";
  const ScanResult scan = renderSceneText (scene, sourceDir () + "/data/models");
  int checked = 0;
  for (const SuperquadricPart &part : scan.parts)
  {
    if (part.label != 1 && part.label != 100001) // cylinder A of the H-object, the free cylinder
      continue;
    const Eigen::Matrix3Xd points = labelledPoints (scan, {part.label});
    ASSERT_GE (points.cols (), 500);
    FitOptions approximate;
    approximate.cost = FitCost::APPROXIMATE_DISTANCE;
    const FitResult fit = SuperquadricFitter (approximate).fit (points);
    ASSERT_TRUE (fit.success);
    Eigen::Vector3d size = fit.model.getSize (), truth = part.model.getSize ();
    std::sort (size.data (), size.data () + 3);
    std::sort (truth.data (), truth.data () + 3);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR (size[k], truth[k], 0.5 * truth[k]) << "part " << part.label << " axis " << k;
    EXPECT_LE ((fit.model.getTranslation () - part.model.getTranslation ()).norm (), 0.5 * truth[0])
        << "part " << part.label;
    std::cout << "  part " << part.label << ": approximate-distance fit " << fit.model.getSize ().transpose () << " at "
              << fit.model.getTranslation ().transpose () << ", truth " << part.model.getSize ().transpose () << " at "
              << part.model.getTranslation ().transpose () << "\n";
    // The reason for the cost: the Solina-Bajcsy fit of the same points is half again too deep (and its size
    // error at least twice as large).
    const FitResult sb = SuperquadricFitter ().fit (points);
    ASSERT_TRUE (sb.success);
    Eigen::Vector3d sb_size = sb.model.getSize ();
    std::sort (sb_size.data (), sb_size.data () + 3);
    EXPECT_GT (sb_size[1], 1.5 * truth[1]) << "part " << part.label;
    EXPECT_LT (std::abs (size.maxCoeff () - truth.maxCoeff ()) + std::abs (size[1] - truth[1]),
               0.5 * (std::abs (sb_size.maxCoeff () - truth.maxCoeff ()) + std::abs (sb_size[1] - truth[1])))
        << "part " << part.label;
    std::cout << "  part " << part.label << ": Solina-Bajcsy fit " << sb.model.getSize ().transpose () << " at "
              << sb.model.getTranslation ().transpose () << "\n";
    ++checked;
  }
  EXPECT_EQ (checked, 2);
}

TEST (FittingAccuracy, GaussianNoise001)
{
  EXPECT_GE (posesWithin (0.01, 0.0, Scenario::NOISE, false, 1.5), atLeast (19));
}

TEST (FittingAccuracy, GaussianNoise005)
{
  EXPECT_GE (posesWithin (0.05, 0.0, Scenario::NOISE, false, 1.5), atLeast (19));
}

TEST (FittingAccuracy, RobustWith20PercentOutliers)
{
  EXPECT_GE (posesWithin (0.01, 0.2, Scenario::NOISE, true, 1.5), atLeast (19));
}

TEST (FittingAccuracy, RobustWith50PercentOutliers)
{
  EXPECT_GE (posesWithin (0.01, 0.5, Scenario::NOISE, true, 1.5), atLeast (19));
}

TEST (FittingAccuracy, RobustWith20PercentOutliersNoise005)
{
  EXPECT_GE (posesWithin (0.05, 0.2, Scenario::NOISE, true, 1.5), atLeast (19));
}

TEST (FittingAccuracy, RobustWith50PercentOutliersNoise005)
{
  EXPECT_GE (posesWithin (0.05, 0.5, Scenario::NOISE, true, 1.5), atLeast (19));
}

TEST (FittingAccuracy, RobustOneSidedWith20PercentOutliers)
{
  EXPECT_GE (posesWithin (0.01, 0.2, Scenario::ONE_SIDED, true, 3.0), atLeast (16));
}

TEST (FittingAccuracy, RobustModeOnCleanDataLosesNothing)
{
  EXPECT_GE (posesWithin (0.01, 0.0, Scenario::NOISE, true, 1.5), atLeast (19));
}

TEST (FittingAccuracy, OneSidedViews)
{
  EXPECT_GE (posesWithin (0.01, 0.0, Scenario::ONE_SIDED, false, 3.0), atLeast (16));
}

TEST (FittingAccuracy, ScannedFigurinePartsStayTheSizeOfTheirPoints)
{
  // The figurine of the benchmark sets, scanned from above at 45 degrees (pcl_sq_make_sets' first isolated view).
  // A thigh seen from one side is also fitted well by a superquadric some 25 times its length whose flank passes
  // through it; the size bound keeps every part's fit near the size of its points.
  const ScanResult scan = renderSceneText (figurineViewScene (), sourceDir () + "/data/models");
  int fitted = 0;
  for (const SuperquadricPart &part : scan.parts)
  {
    const Eigen::Matrix3Xd points = labelledPoints (scan, {part.label});
    if (points.cols () < 200)
      continue;
    const FitResult fit = SuperquadricFitter ().fit (points);
    ASSERT_TRUE (fit.success);
    ++fitted;
    const Eigen::Vector3d centroid = points.rowwise ().mean ();
    const double rms_radius = std::sqrt ((points.colwise () - centroid).squaredNorm () / points.cols ());
    EXPECT_LE (fit.model.getSize ().maxCoeff (), FitOptions ().max_size_factor * rms_radius * (1.0 + 1e-9));
    const double true_size = part.model.getSize ().maxCoeff ();
    EXPECT_LE (fit.model.getSize ().maxCoeff (), 2.0 * true_size) << "part " << part.label;
    EXPECT_LE ((fit.model.getTranslation () - part.model.getTranslation ()).norm (), 2.0 * true_size)
        << "part " << part.label;
  }
  EXPECT_GE (fitted, 6);
}

TEST (OneSidedEstimate, PutsTheSolidBehindTheSurfaceItsPointsCurveAwayTo)
{
  // The front half of a lying cylinder (7, 7, 17) seen along -y and along +y: the estimate's centre is behind the
  // surface, on the cylinder's axis, as deep as the cylinder is wide (initialEstimate() puts it in the surface).
  const Superquadric truth (Eigen::Vector3d (7.0, 7.0, 17.0), 0.3, 1.0, Eigen::Vector3d (10.0, 20.0, 30.0),
                            Eigen::AngleAxisd (M_PI / 2, Eigen::Vector3d::UnitX ()).toRotationMatrix ()
                                * Eigen::AngleAxisd (M_PI / 2, Eigen::Vector3d::UnitY ()).toRotationMatrix ());
  for (const double side : {1.0, -1.0})
  {
    const Eigen::Matrix3Xd points = oneSidedSurface (truth, 800, 0.0, Eigen::Vector3d (0.0, side, 0.0), 3);
    const double box_error =
        (SuperquadricFitter::initialEstimate (points, 2).getTranslation () - truth.getTranslation ()).norm ();
    EXPECT_GT (box_error, 2.5) << "side " << side; // what the estimate is for
    for (const bool from_curvature : {false, true})
    {
      // The quadratic height field underestimates the radius of a whole half-cylinder (its rim is steep): the
      // curvature variant lands between the box estimate and the truth.
      const Superquadric estimate = SuperquadricFitter::oneSidedEstimate (points, 2, from_curvature);
      const double error = (estimate.getTranslation () - truth.getTranslation ()).norm ();
      EXPECT_LT (error, from_curvature ? 0.5 * (box_error + 2.0) : 1.0)
          << "side " << side << " curvature " << from_curvature << ": " << estimate.getTranslation ().transpose ();
      Eigen::Vector3d size = estimate.getSize ();
      std::sort (size.data (), size.data () + 3);
      EXPECT_NEAR (size[0], 7.0, from_curvature ? 3.0 : 1.0);
      EXPECT_NEAR (size[1], 7.0, 1.0);
      EXPECT_NEAR (size[2], 17.0, 1.5);
    }
  }
  // Flat points: nothing to go by, the box estimate.
  const Eigen::Matrix3Xd flat = noisySurface (Superquadric (Eigen::Vector3d (5.0, 3.0, 1e-3), 0.1, 0.1), 300, 0.0, 4);
  EXPECT_TRUE (SuperquadricFitter::oneSidedEstimate (flat, 2, true).isValid ());
}

TEST (FittingAccuracy, ScannedLimbsKeepTheirVolume)
{
  // The figurine's limbs scanned from four sides, each fitted the way the segmenter's superquadric family makes a
  // part's final fit (refine() from its first fit). A half limb seen from the side is fitted nearly as well by
  // superquadrics two to three times its volume (deeper along the line of sight); started only from the points'
  // own box, the fit lands there for most limbs, and the recognition's volume constraints then reject the part.
  // The one-sided restarts (a round solid behind the surface) and the smallest of the equally good restarts keep
  // the volume near the truth's; the depth prior (seen from the sensor) keeps the depth along the line of sight
  // near the truth's where the restarts leave it deeper.
  const double az[] = {45.0, 135.0, 225.0, 315.0};
  std::vector<double> ratio, ratio_box_only, depth, depth_no_prior;
  SuperquadricFamily no_prior;
  no_prior.setDepthPriorWeight (0.0);
  FitOptions box_only = SuperquadricFamily::defaultFitOptions ();
  box_only.one_sided_restarts = false;
  box_only.restart_volume_tolerance = 0.0;
  for (const double a : az)
  {
    const double r = 459.627, rad = a * M_PI / 180.0;
    const std::string scene = std::string (R"({"format": "pcl_superquadric.scene", "version": 1, "units": "mm",
      "seed": 2007, "noise": {"range_sigma": 0.2},
      "objects": [{"model": "figurine.json", "pose": {"euler_zyz_deg": [86.421, 0, 0], "t": [0, 0, 77]}}],
      "planes": [{"normal": [0, 0, 1], "point": [0, 0, 0]}],
      "sensor": {"width": 450, "height": 450, "fov_deg": 30, "look_at": [0, 0, 40], "position": [)") +
                              std::to_string (r * std::cos (rad)) + ", " + std::to_string (r * std::sin (rad)) +
                              R"(, 425.673], "up": [0, 0, 1]}})";
    const ScanResult scan = renderSceneText (scene, sourceDir () + "/data/models");
    const Eigen::Vector3d sensor (r * std::cos (rad), r * std::sin (rad), 425.673);
    for (const SuperquadricPart &part : scan.parts)
    {
      if (part.label <= 2) // head and torso: seen large enough to be well determined
        continue;
      const Eigen::Matrix3Xd points = labelledPoints (scan, {part.label});
      if (points.cols () < 150)
        continue;
      const SuperquadricFamily family;
      const auto first = family.fit (points, nullptr);
      ASSERT_TRUE (first);
      const auto final_fit = family.refine (points, *first, sensor);
      const auto final_no_prior = no_prior.refine (points, *first, sensor);
      const FitResult old = SuperquadricFitter (box_only).fit (points);
      ASSERT_TRUE (final_fit && final_no_prior && old.success);
      ratio.push_back (final_fit->toPart ().model.volume () / part.model.volume ());
      ratio_box_only.push_back (old.model.volume () / part.model.volume ());
      const DepthPrior sight (points, sensor, 1.0, 1.0); // only its line of sight
      depth.push_back (sight.halfDepth (final_fit->toPart ().model) / sight.halfDepth (part.model));
      depth_no_prior.push_back (sight.halfDepth (final_no_prior->toPart ().model) / sight.halfDepth (part.model));
    }
  }
  ASSERT_GE (ratio.size (), 16u);
  auto quantile = [] (std::vector<double> v, double q) {
    std::sort (v.begin (), v.end ());
    return v[static_cast<std::size_t> (q * (v.size () - 1))];
  };
  std::cout << "  " << ratio.size () << " limbs, volume / true volume: median " << quantile (ratio, 0.5) << ", 90% "
            << quantile (ratio, 0.9) << " (from the box only: " << quantile (ratio_box_only, 0.5) << ", "
            << quantile (ratio_box_only, 0.9) << ")\n";
  std::cout << "  half depth along the line of sight / true: median " << quantile (depth, 0.5) << ", 90% "
            << quantile (depth, 0.9) << " (without the depth prior: " << quantile (depth_no_prior, 0.5) << ", "
            << quantile (depth_no_prior, 0.9) << ")\n";
  EXPECT_LE (quantile (ratio, 0.5), 1.5);
  EXPECT_GE (quantile (ratio, 0.5), 0.75);
  EXPECT_LE (quantile (ratio, 0.9), 3.0);
  EXPECT_GT (quantile (ratio_box_only, 0.5), 1.5 * quantile (ratio, 0.5)); // what the restarts are for
  // Measured: median 1.02, 90th percentile 1.12, the same without the prior (these limbs are seen well enough for
  // their depth; the prior does not bind).
  EXPECT_LE (quantile (depth, 0.5), 1.2);
  EXPECT_LE (quantile (depth, 0.9), quantile (depth_no_prior, 0.9) + 1e-6);
}

TEST (FittingAccuracy, AStraightArmIsOneCylinderToTheSensor)
{
  // Why the ideal sets' segmentation bar is partly out of reach: the ideal figurine's upper arm (5, 5, 13) and
  // forearm (5, 5, 10) have one cross-section and flat ends, so with the elbow straight (the neutral pose) their
  // scanned points are one superquadric's to within the sensor noise (0.2 mm); bent by 40 degrees less so.
  // The ground truth of the benchmark sets still counts them as two parts.
  auto scanArm = [] (double elbow_deg) {
    const std::string scene =
        std::string (R"({"format": "pcl_superquadric.scene", "version": 1, "units": "mm", "seed": 2007,
      "noise": {"range_sigma": 0.2},
      "objects": [{"model": "figurine.json", "pose": {"euler_zyz_deg": [86.421, 0, 0], "t": [0, 0, 77]},
                   "joint_angles_deg": {"forearm_1": [0, )") +
        std::to_string (elbow_deg) + R"(, 0]}}],
      "planes": [{"normal": [0, 0, 1], "point": [0, 0, 0]}],
      "sensor": {"width": 450, "height": 450, "fov_deg": 30, "look_at": [0, 0, 40],
                 "position": [325.005, 325.005, 425.673], "up": [0, 0, 1]}})";
    const ScanResult scan = renderSceneText (scene, sourceDir () + "/data/models");
    return labelledPoints (scan, {3, 7}); // upper_arm_1, forearm_1
  };
  FitOptions approximate;
  approximate.cost = FitCost::APPROXIMATE_DISTANCE;
  double rms[2], beyond[2];
  int k = 0;
  for (double elbow : {0.0, 40.0})
  {
    const Eigen::Matrix3Xd points = scanArm (elbow);
    ASSERT_GE (points.cols (), 500) << "elbow " << elbow;
    const FitResult fit = SuperquadricFitter (approximate).fit (points);
    ASSERT_TRUE (fit.success);
    double sum = 0.0;
    int far = 0;
    for (Eigen::Index i = 0; i < points.cols (); ++i)
    {
      const double d = fit.model.approximateDistance (points.col (i));
      sum += d * d;
      far += d > 0.6; // three times the sensor noise
    }
    rms[k] = std::sqrt (sum / points.cols ());
    beyond[k] = static_cast<double> (far) / points.cols ();
    std::cout << "  elbow " << elbow << " deg: one superquadric " << fit.model.getSize ().transpose ()
              << ", RMS distance " << rms[k] << " mm, " << 100.0 * beyond[k] << "% beyond 0.6 mm, "
              << points.cols () << " points\n";
    ++k;
  }
  EXPECT_LT (rms[0], 0.2);             // straight: the sensor noise (0.2 mm)...
  EXPECT_LT (beyond[0], 0.01);         // ... and hardly a point beyond three times it
  // Bent, one superquadric (a fat blob) does worse; the segmenter, with two candidates, separates such arms.
  EXPECT_GT (rms[1], 1.5 * rms[0]);
  EXPECT_GT (beyond[1], beyond[0]);
}

TEST (FittingAccuracy, PlainFitIsNotRobust)
{
  // The reason the robust mode exists: plain least squares is ruined by 50% outliers.
  EXPECT_LE (posesWithin (0.01, 0.5, Scenario::NOISE, false, 1.5), atMost (2));
}

TEST (Fitting, WarmStartConvergesFromNearbyGuess)
{
  std::mt19937 rng (5);
  const Superquadric truth = truthForPose (0, rng);
  const Eigen::Matrix3Xd points = noisySurface (truth, 1000, 0.005, 1);
  Superquadric guess = truth;
  guess.setSize (truth.getSize () * 1.2);
  guess.setTranslation (truth.getTranslation () + Eigen::Vector3d (0.1, -0.1, 0.05));
  const FitResult fit = SuperquadricFitter ().fit (points, guess);
  ASSERT_TRUE (fit.success);
  EXPECT_LT (surfaceChamfer (fit.model, truth, 1500, 3), 1.5 * surfaceChamfer (truth, truth, 1500, 3));
}

TEST (Fitting, PoseOnlyKeepsSizeAndShapeAndRecoversPose)
{
  std::mt19937 rng (6);
  const Superquadric truth = truthForPose (1, rng);
  const Eigen::Matrix3Xd points = noisySurface (truth, 1000, 0.005, 2);
  Superquadric guess = truth;
  guess.setTranslation (truth.getTranslation () + Eigen::Vector3d (0.15, 0.1, -0.1));
  guess.setRotation (truth.getRotation () * Eigen::AngleAxisd (0.2, Eigen::Vector3d (1, 1, 0).normalized ()));
  FitOptions options;
  options.mode = FitMode::POSE_ONLY;
  const FitResult fit = SuperquadricFitter (options).fit (points, guess);
  ASSERT_TRUE (fit.success);
  EXPECT_TRUE (fit.model.getSize ().isApprox (truth.getSize (), 1e-12));
  EXPECT_DOUBLE_EQ (fit.model.getEpsilon1 (), kE1);
  EXPECT_DOUBLE_EQ (fit.model.getEpsilon2 (), kE2);
  EXPECT_LT ((fit.model.getTranslation () - truth.getTranslation ()).norm (), 0.01);
  EXPECT_LT (surfaceChamfer (fit.model, truth, 1500, 3), 1.2 * surfaceChamfer (truth, truth, 1500, 3));
}

TEST (Fitting, ExponentBoundsAreRespected)
{
  std::mt19937 rng (7);
  const Superquadric box (Eigen::Vector3d (1.0, 0.8, 0.6), 0.1, 0.1, Eigen::Vector3d::Zero (), randomRotation (rng));
  FitOptions options;
  options.min_epsilon = 0.3;
  options.max_epsilon = 1.0;
  const FitResult fit = SuperquadricFitter (options).fit (noisySurface (box, 1000, 0.0, 3));
  ASSERT_TRUE (fit.success);
  EXPECT_GE (fit.model.getEpsilon1 (), 0.3 - 1e-12);
  EXPECT_GE (fit.model.getEpsilon2 (), 0.3 - 1e-12);
  EXPECT_LE (fit.model.getEpsilon1 (), 1.0 + 1e-12);
}

TEST (Fitting, ReportsResidualAndIterations)
{
  std::mt19937 rng (8);
  const Superquadric truth = truthForPose (2, rng);
  const FitResult fit = SuperquadricFitter ().fit (noisySurface (truth, 1000, 0.01, 4));
  ASSERT_TRUE (fit.success);
  EXPECT_GT (fit.iterations, 0);
  EXPECT_TRUE (fit.converged);
  EXPECT_NEAR (fit.rms_distance, 0.01 * std::sqrt (3.0), 0.01); // ~ the noise (3-D Gaussian, radial component)
}

TEST (FittingBadInput, EmptyAndTooFewPoints)
{
  const SuperquadricFitter fitter;
  EXPECT_FALSE (fitter.fit (Eigen::Matrix3Xd (3, 0)).success);
  EXPECT_FALSE (fitter.fit (Eigen::Matrix3Xd::Random (3, 10)).success);
}

TEST (FittingBadInput, InvalidOptionsGiveNoFitAndAMessage)
{
  const Eigen::Matrix3Xd points = noisySurface (Superquadric (), 500, 0.0, 9);
  for (const auto &set : std::vector<std::function<void (FitOptions &)>> {
           [] (FitOptions &o) { o.max_size_factor = 0.0; },
           [] (FitOptions &o) { o.max_size_factor = std::nan (""); },
           [] (FitOptions &o) { o.min_epsilon = 0.0; },
           [] (FitOptions &o) { o.min_epsilon = 1.5; o.max_epsilon = 0.5; },
           [] (FitOptions &o) { o.restart_volume_tolerance = -0.1; },
           [] (FitOptions &o) { o.restart_volume_tolerance = std::nan (""); }})
  {
    FitOptions options;
    set (options);
    const FitResult fit = SuperquadricFitter (options).fit (points);
    EXPECT_FALSE (fit.success);
    EXPECT_NE (fit.message.find ("invalid fit options"), std::string::npos) << fit.message;
    EXPECT_FALSE (SuperquadricFitter (options).fit (points, Superquadric ()).success);
  }
}

TEST (FittingBadInput, NonFinitePoints)
{
  Eigen::Matrix3Xd points = Eigen::Matrix3Xd::Random (3, 100);
  points (1, 50) = std::numeric_limits<double>::quiet_NaN ();
  EXPECT_FALSE (SuperquadricFitter ().fit (points).success);
}

TEST (FittingBadInput, DuplicatedPointsGiveNoFitAndNoNaN)
{
  Eigen::Matrix3Xd points (3, 200);
  points.colwise () = Eigen::Vector3d (1.0, 2.0, 3.0);
  const FitResult fit = SuperquadricFitter ().fit (points);
  EXPECT_FALSE (fit.success);
  EXPECT_TRUE (fit.model.toParameters ().allFinite ());
}

TEST (FittingBadInput, CollinearAndCoplanarPointsStayFinite)
{
  Eigen::Matrix3Xd line (3, 200), plane (3, 400);
  for (int i = 0; i < 200; ++i)
    line.col (i) = Eigen::Vector3d (1.0, 2.0, 3.0) * (i / 200.0);
  std::mt19937 rng (1);
  std::uniform_real_distribution<double> u (-1.0, 1.0);
  for (int i = 0; i < 400; ++i)
    plane.col (i) = Eigen::Vector3d (u (rng), u (rng), 0.0);
  for (const Eigen::Matrix3Xd *pts : {&line, &plane})
  {
    const FitResult fit = SuperquadricFitter ().fit (*pts);
    EXPECT_TRUE (fit.model.toParameters ().allFinite ());
    if (fit.success)
    {
      EXPECT_TRUE (fit.model.isValid ());
      EXPECT_TRUE (std::isfinite (fit.rms_distance));
    }
  }
}

TEST (FittingBadInput, CoordinatesAroundOneMillion)
{
  std::mt19937 rng (9);
  Superquadric truth = truthForPose (3, rng);
  truth.setTranslation (Eigen::Vector3d (1e6, -1e6, 2e6));
  const FitResult fit = SuperquadricFitter ().fit (noisySurface (truth, 2000, 0.01, 5));
  ASSERT_TRUE (fit.success);
  EXPECT_LT (surfaceChamfer (fit.model, truth, 1000, 2), 1.5 * surfaceChamfer (truth, truth, 1000, 2));
}
