/*
 * Tests of the simulator's Kinect-like sensor model (SensorModel::KINECT): defaults and units, depth noise
 * growing with z^2, disparity quantisation, missing depth at edges and out of the depth range, projector
 * shadows, determinism; and that the default structured-light mode still reproduces the committed scans.
 */
#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/simulation/scene_description.h>

#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>

#include <gtest/gtest.h>

#include "scene_rendering.h"
#include "test_paths.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <set>
#include <string>

namespace sq = pcl::superquadric;
using Eigen::Vector3d;

namespace
{
bool
parse (const std::string &text, sq::SceneDescription &scene, std::string &error)
{
  return sq::parseSceneDescription (text, "/tmp", scene, error);
}

sq::ScanResult
render (const std::string &text, int threads = 0)
{
  return sq::test::renderSceneText (text, "/tmp", threads);
}

/** A metre-scale scene with a Kinect sensor of \a width x \a height pixels and the given extra members
  * (\a kinect: members of "sensor.kinect"; \a sensor: more members of "sensor"). */
std::string
kinectScene (const std::string &members, const std::string &kinect = "", const std::string &sensor = "",
             int width = 160, int height = 120)
{
  return R"({"format": "pcl_superquadric.scene", "version": 1, "units": "m",
             "sensor": {"model": "kinect", "width": )" +
         std::to_string (width) + R"(, "height": )" + std::to_string (height) +
         (sensor.empty () ? "" : ", " + sensor) + R"(, "kinect": {)" + kinect + "}}" +
         (members.empty () ? "" : ", " + members) + "}";
}

/** A wall facing the camera at depth \a depth: camera at the origin looking down -z. */
std::string
wallScene (double depth, const std::string &kinect)
{
  return kinectScene (R"("planes": [{"point": [0, 0, )" + std::to_string (-depth) + R"(], "normal": [0, 0, 1]}])",
                      kinect, R"("position": [0, 0, 0], "look_at": [0, 0, -1], "up": [0, 1, 0])");
}

/** Standard deviation and mean of the measured depth (-z) of the finite points. */
void
depthStats (const pcl::PointCloud<pcl::PointXYZL> &cloud, double &mean, double &sd, std::size_t &n)
{
  double sum = 0.0, sum2 = 0.0;
  n = 0;
  for (const auto &p : cloud.points)
    if (std::isfinite (p.z))
    {
      sum += -p.z;
      sum2 += static_cast<double> (p.z) * p.z;
      ++n;
    }
  mean = sum / n;
  sd = std::sqrt (std::max (0.0, sum2 / n - mean * mean));
}

bool
sameBits (const pcl::PointCloud<pcl::PointXYZL> &a, const pcl::PointCloud<pcl::PointXYZL> &b)
{
  if (a.size () != b.size () || a.width != b.width || a.height != b.height)
    return false;
  for (std::size_t i = 0; i < a.size (); ++i)
    if (std::memcmp (&a[i].x, &b[i].x, 3 * sizeof (float)) != 0 || a[i].label != b[i].label)
      return false;
  return true;
}

/** Boxes and a cylinder on a table, about 1.2 m from the sensor. */
const char *const kTable = R"("planes": [{"point": [0, 0, 0], "normal": [0, 0, 1]}],
    "boxes": [{"size": [0.08, 0.06, 0.05], "t": [-0.12, 0.05, 0.05], "euler_zyz_deg": [20, 0, 0]}],
    "superquadrics": [{"a": [0.04, 0.04, 0.09], "e": [0.1, 1.0], "t": [0.12, -0.02, 0.09]}])";
/** Horizontally neighbouring finite pixels: the fraction at equal depth, and the median non-zero |dz| / z^2 (z
  * along the sensor's optical axis) among the pairs under 0.02 (no depth jump). */
void
depthSteps (const pcl::PointCloud<pcl::PointXYZ> &cloud, double &equal_fraction, double &median_step)
{
  const Eigen::Vector3f o = cloud.sensor_origin_.head<3> ();
  const Eigen::Vector3f axis = cloud.sensor_orientation_.toRotationMatrix ().col (2);
  std::vector<double> steps;
  std::size_t pairs = 0, equal = 0;
  for (std::uint32_t v = 0; v < cloud.height; ++v)
    for (std::uint32_t u = 0; u + 1 < cloud.width; ++u)
    {
      const auto &a = cloud.at (u, v), &b = cloud.at (u + 1, v);
      if (!std::isfinite (a.z) || !std::isfinite (b.z))
        continue;
      const double za = (a.getVector3fMap () - o).dot (axis), zb = (b.getVector3fMap () - o).dot (axis);
      const double step = std::abs (za - zb) / (za * za);
      ++pairs;
      if (step < 1e-5)
        ++equal;
      else if (step < 0.02)
        steps.push_back (step);
    }
  equal_fraction = pairs ? static_cast<double> (equal) / pairs : 0.0;
  std::sort (steps.begin (), steps.end ());
  median_step = steps.empty () ? 0.0 : steps[steps.size () / 2];
}
} // namespace

TEST (KinectSensor, DefaultsAndUnits)
{
  sq::SceneDescription scene;
  std::string error;
  ASSERT_TRUE (parse (R"({"format": "pcl_superquadric.scene", "version": 1, "units": "m", "sensor": {"model": "kinect"}})",
                      scene, error)) << error;
  EXPECT_EQ (scene.sensor.model, sq::SensorModel::KINECT);
  EXPECT_EQ (scene.sensor.width, 640);
  EXPECT_EQ (scene.sensor.height, 480);
  EXPECT_NEAR (0.5 * 640 / std::tan (0.5 * scene.sensor.fov_deg * M_PI / 180.0), 580.0, 1e-9);
  EXPECT_DOUBLE_EQ (scene.sensor.kinect.baseline, 0.075);
  EXPECT_DOUBLE_EQ (scene.sensor.kinect.min_depth, 0.5);
  EXPECT_DOUBLE_EQ (scene.sensor.kinect.max_depth, 4.0);
  // The IR projector shadows are on, one baseline to the camera's right.
  EXPECT_TRUE (scene.shadows);
  EXPECT_NEAR (scene.projector_offset.norm (), 0.075, 1e-12);
  // In millimetres, lengths scale and the noise coefficient (1 / length) scales inversely.
  ASSERT_TRUE (parse (R"({"format": "pcl_superquadric.scene", "version": 1, "units": "mm", "sensor": {"model": "kinect"}})",
                      scene, error)) << error;
  EXPECT_DOUBLE_EQ (scene.sensor.kinect.baseline, 75.0);
  EXPECT_DOUBLE_EQ (scene.sensor.kinect.min_depth, 500.0);
  EXPECT_NEAR (scene.sensor.kinect.sigma_coefficient, 1.425e-6, 1e-18);
  // The default model is today's structured-light scanner.
  ASSERT_TRUE (parse (R"({"format": "pcl_superquadric.scene", "version": 1})", scene, error)) << error;
  EXPECT_EQ (scene.sensor.model, sq::SensorModel::STRUCTURED_LIGHT);
  EXPECT_FALSE (scene.shadows);
  // Overrides and errors.
  ASSERT_TRUE (parse (kinectScene ("", R"("baseline": 0.1, "projector_shadows": false, "edge_width_px": 2)"), scene, error))
      << error;
  EXPECT_DOUBLE_EQ (scene.sensor.kinect.baseline, 0.1);
  EXPECT_EQ (scene.sensor.kinect.edge_width_px, 2);
  EXPECT_FALSE (scene.shadows);
  EXPECT_FALSE (parse (kinectScene ("", R"("edge_width_px": -1)"), scene, error));
  EXPECT_EQ (error.rfind ("sensor.kinect.edge_width_px:", 0), 0u) << error;
  EXPECT_FALSE (parse (kinectScene ("", R"("min_depth": 5)"), scene, error));
  EXPECT_EQ (error.rfind ("sensor.kinect.max_depth:", 0), 0u) << error;
  EXPECT_FALSE (parse (kinectScene ("", R"("colour": 1)"), scene, error));
  EXPECT_EQ (error.rfind ("sensor.kinect.colour:", 0), 0u) << error;
  EXPECT_FALSE (parse (R"({"format": "pcl_superquadric.scene", "version": 1, "sensor": {"model": "tof"}})", scene, error));
  EXPECT_EQ (error.rfind ("sensor.model:", 0), 0u) << error;
  EXPECT_FALSE (parse (R"({"format": "pcl_superquadric.scene", "version": 1, "sensor": {"kinect": {}}})", scene, error));
  EXPECT_EQ (error.rfind ("sensor.kinect:", 0), 0u) << error;
}

TEST (KinectSensor, DepthNoiseGrowsWithTheSquareOfTheDepth)
{
  const double c = 1.425e-3;
  for (const double depth : {1.0, 2.5})
  {
    // Without quantisation: sigma_z = c z^2 exactly.
    double mean, sd;
    std::size_t n;
    depthStats (render (wallScene (depth, R"("disparity_step_px": 0)")).cloud, mean, sd, n);
    ASSERT_GT (n, 15000u);
    EXPECT_NEAR (mean, depth, 4.0 * c * depth * depth / std::sqrt (static_cast<double> (n)));
    EXPECT_NEAR (sd, c * depth * depth, 0.03 * c * depth * depth) << "depth " << depth;
    // With the default 1/8 pixel disparity steps the quantisation adds its uniform error: the variance is
    // sigma^2 + step^2 / 12 with step = z^2 q / (f b).
    const double step = depth * depth * 0.125 / (580.0 * 0.075);
    depthStats (render (wallScene (depth, "")).cloud, mean, sd, n);
    const double expected = std::sqrt (std::pow (c * depth * depth, 2) + step * step / 12.0);
    EXPECT_NEAR (sd, expected, 0.08 * expected) << "depth " << depth;
  }
}

TEST (KinectSensor, DepthComesInDisparitySteps)
{
  // A table seen obliquely (the camera rolled, so that every row spans many depths), no random noise: every depth is f b / (k q) for an integer k, the steps between
  // neighbouring depth values are z^2 q / (f b), and depths outside [0.5, 4] m are missing.
  const sq::ScanResult r = render (kinectScene (R"("planes": [{"point": [0, 0, 0], "normal": [0, 0, 1]}])",
                                                R"("sigma_coefficient": 0, "edge_width_px": 0)",
                                                R"("position": [0, -1.2, 0.6], "look_at": [0, 0, 0], "up": [0.5, 0, 1])"));
  const Vector3d origin (0, -1.2, 0.6);
  const Vector3d axis = (Vector3d (0, 0, 0) - origin).normalized ();
  const double fb = 580.0 * 0.075, q = 0.125;
  std::set<double> depths;
  std::size_t n = 0;
  for (const auto &p : r.cloud.points)
  {
    if (!std::isfinite (p.x))
      continue;
    const double z = (Vector3d (p.x, p.y, p.z) - origin).dot (axis);
    const double k = fb / (z * q);
    ASSERT_NEAR (k, std::round (k), 2e-3) << "depth " << z;
    ASSERT_GE (z, 0.5 - 1e-6);
    ASSERT_LE (z, 4.0 + 1e-6);
    depths.insert (fb / (std::round (k) * q));
    ++n;
  }
  ASSERT_GT (n, 5000u);
  ASSERT_GT (depths.size (), 20u);
  EXPECT_LT (depths.size (), n / 10);
  // Consecutive levels are one step apart (the table is continuous, so no level is skipped; below 0.8 m, near
  // the image corner, the pixels sample the levels too sparsely).
  for (auto it = std::next (depths.begin ()); it != depths.end (); ++it)
  {
    if (*std::prev (it) < 0.8)
      continue;
    const double z = *it, step = z * z * q / fb;
    EXPECT_NEAR (z - *std::prev (it), step, 0.02 * step + 1e-9) << "at depth " << z;
  }
  // The horizon is beyond 4 m: those pixels are out of range.
  EXPECT_GT (r.out_of_range_pixels, 100u);
}

TEST (KinectSensor, NoDepthNextToDepthJumps)
{
  const sq::ScanResult edges = render (kinectScene (kTable, R"("projector_shadows": false)"));
  const sq::ScanResult none = render (kinectScene (kTable, R"("projector_shadows": false, "edge_width_px": 0)"));
  const int w = static_cast<int> (none.cloud.width), h = static_cast<int> (none.cloud.height);
  EXPECT_EQ (none.edge_pixels, 0u);
  ASSERT_GT (edges.edge_pixels, 50u);
  std::size_t removed = 0, jumps = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
    {
      const auto &a = none.cloud.at (u, v), &b = edges.cloud.at (u, v);
      if (std::isfinite (b.x))
      {
        // What stays is unchanged.
        ASSERT_EQ (std::memcmp (&a.x, &b.x, 3 * sizeof (float)), 0);
        continue;
      }
      removed += std::isfinite (a.x);
    }
  EXPECT_EQ (removed, edges.edge_pixels);
  // Both sides of every clear depth jump (neighbours more than 12% apart along a row; the threshold is 2% per
  // native pixel, 8% at this quarter resolution) have lost their depth.
  const Vector3d origin = Vector3d (0.0, -0.9, 0.8);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u + 1 < w; ++u)
    {
      const auto &p = none.cloud.at (u, v), &q = none.cloud.at (u + 1, v);
      if (!std::isfinite (p.x) || !std::isfinite (q.x))
        continue;
      const double zp = (Vector3d (p.x, p.y, p.z) - origin).norm (), zq = (Vector3d (q.x, q.y, q.z) - origin).norm ();
      if (std::abs (zp - zq) > 0.12 * std::min (zp, zq))
      {
        ++jumps;
        EXPECT_FALSE (std::isfinite (edges.cloud.at (u, v).x)) << u << "," << v;
        EXPECT_FALSE (std::isfinite (edges.cloud.at (u + 1, v).x)) << u + 1 << "," << v;
      }
    }
  EXPECT_GT (jumps, 10u);
  // The objects keep most of their pixels.
  for (std::size_t i = 0; i < edges.parts.size (); ++i)
    EXPECT_GT (edges.parts[i].support, none.parts[i].support / 2) << edges.parts[i].label;
}

TEST (KinectSensor, ProjectorShadows)
{
  const sq::ScanResult on = render (kinectScene (kTable));
  const sq::ScanResult off = render (kinectScene (kTable, R"("projector_shadows": false)"));
  EXPECT_EQ (off.shadowed_pixels, 0u);
  EXPECT_GT (on.shadowed_pixels, 20u);
}

TEST (KinectSensor, DeterministicForAnyThreadCount)
{
  const std::string text = kinectScene (std::string (kTable) + R"(, "realism": {"level": "realistic"}, "seed": 3)");
  const int saved = omp_get_max_threads ();
  omp_set_num_threads (1);
  const sq::ScanResult a = render (text);
  omp_set_num_threads (saved);
  const sq::ScanResult b = render (text, 2);
  EXPECT_TRUE (sameBits (a.cloud, b.cloud));
  EXPECT_EQ (a.edge_pixels, b.edge_pixels);
  EXPECT_EQ (a.shadowed_pixels, b.shadowed_pixels);
  std::string other = text;
  other.replace (other.find ("\"seed\": 3"), 9, "\"seed\": 4");
  EXPECT_FALSE (sameBits (a.cloud, render (other, 2).cloud));
}

TEST (KinectSensor, StructuredLightScansAreUnchanged)
{
  // The default sensor reproduces the committed scans bit for bit.
  for (const char *name : {"simple_h_object_view1", "isolated_walking_view1"})
  {
    const std::string base = sq::test::sourceDir () + "/data/scans/" + name;
    sq::SceneDescription scene;
    std::string error;
    ASSERT_TRUE (sq::loadSceneDescription (base + ".scene.json", scene, error)) << error;
    sq::ScanResult r;
    ASSERT_TRUE (sq::renderScene (scene, r, error)) << error;
    pcl::PointCloud<pcl::PointXYZL> committed;
    ASSERT_EQ (pcl::io::loadPCDFile (base + ".pcd", committed), 0);
    EXPECT_TRUE (sameBits (r.cloud, committed)) << name;
  }
}

TEST (KinectSensor, RealKinectDepthIsQuantisedLikeTheModel)
{
  // The real Kinect clouds (mOSD) come in the model's 1/8 pixel disparity steps: the median non-zero depth
  // difference of neighbouring pixels is one step, 0.125 / (580 * 0.075) z^2, and most neighbours share a depth.
  const double model_step = 0.125 / (580.0 * 0.075);
  pcl::PointCloud<pcl::PointXYZ> simulated;
  pcl::copyPointCloud (render (kinectScene (kTable, "", "", 640, 480)).cloud, simulated);
  double sim_equal, sim_step;
  depthSteps (simulated, sim_equal, sim_step);
  EXPECT_NEAR (sim_step, model_step, 0.02 * model_step);
  const std::string dir = std::string (PCL_SQ_SHARED_DATA_DIR) + "/real/mOSD/learn/";
  for (const char *name : {"learn0.pcd", "learn33.pcd"})
  {
    if (!std::ifstream (dir + name).good ())
      GTEST_SKIP () << "shared data not available: " << dir + name;
    pcl::PointCloud<pcl::PointXYZ> real;
    ASSERT_EQ (pcl::io::loadPCDFile (dir + name, real), 0);
    double equal, step;
    depthSteps (real, equal, step);
    std::cout << "  " << name << ": " << 100.0 * equal << "% of neighbours at equal depth, median step " << step
              << " z^2 (model " << model_step << "); simulated: " << 100.0 * sim_equal << "%, " << sim_step << "\n";
    EXPECT_NEAR (step, model_step, 0.05 * model_step) << name;
    EXPECT_GT (equal, 0.5) << name;
    // Known difference: the simulated random noise (Khoshelham's coefficient) is larger than these clouds', so
    // fewer simulated neighbours share a depth.
    EXPECT_LT (sim_equal, equal) << name;
  }
}
