/*
 * Test support: scanning a scene given as JSON text.
 */
#pragma once

#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/segmentation/recover_and_select.h>
#include <pcl/superquadric/simulation/scene_description.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace pcl
{
namespace superquadric
{
namespace test
{
/** Parses scene \a text (model paths relative to \a base_dir) and scans it with \a threads threads (0 = all);
  * a parse or scan failure is a test failure (the result is then empty). */
inline ScanResult
renderSceneText (const std::string &text, const std::string &base_dir, int threads = 0)
{
  SceneDescription scene;
  std::string error;
  EXPECT_TRUE (parseSceneDescription (text, base_dir, scene, error)) << error;
  ScanResult result;
  EXPECT_TRUE (renderScene (scene, result, error, threads)) << error;
  return result;
}

/** Loads the scene file \a path and scans it; a failure is a test failure (the result is then empty). */
inline ScanResult
renderSceneFile (const std::string &path)
{
  SceneDescription scene;
  ScanResult result;
  std::string error;
  EXPECT_TRUE (loadSceneDescription (path, scene, error)) << error;
  EXPECT_TRUE (renderScene (scene, result, error)) << error;
  return result;
}

/** The scan as the segmenter's organized grid: its points (non-finite ones invalid) and its sensor pose. */
inline OrganizedPoints
organizedPoints (const ScanResult &scan)
{
  OrganizedPoints grid;
  grid.width = static_cast<int> (scan.cloud.width);
  grid.height = static_cast<int> (scan.cloud.height);
  grid.sensor_origin = scan.cloud.sensor_origin_.head<3> ().cast<double> ();
  grid.sensor_axis = scan.cloud.sensor_orientation_.cast<double> () * Eigen::Vector3d::UnitZ ();
  for (const auto &p : scan.cloud)
  {
    const bool finite = std::isfinite (p.x) && std::isfinite (p.y) && std::isfinite (p.z);
    grid.points.push_back (finite ? Eigen::Vector3d (p.x, p.y, p.z) : Eigen::Vector3d::Zero ());
    grid.valid.push_back (finite ? 1 : 0);
  }
  return grid;
}

/** The figurine of the benchmark sets in its neutral pose on a table, scanned from above at 45 degrees (the view
  * of pcl_sq_make_sets' isolated set, ideal parts, sensor noise 0.2 mm); models in data/models. */
inline const char *
figurineViewScene ()
{
  return R"({"format": "pcl_superquadric.scene", "version": 1, "units": "mm", "seed": 2007,
    "noise": {"range_sigma": 0.2},
    "objects": [{"model": "figurine.json", "pose": {"euler_zyz_deg": [86.421, 0, 0], "t": [0, 0, 77]}}],
    "planes": [{"normal": [0, 0, 1], "point": [0, 0, 0]}],
    "sensor": {"width": 450, "height": 450, "fov_deg": 30, "look_at": [0, 0, 40],
               "position": [325.005, 325.005, 425.673], "up": [0, 0, 1]}})";
}
} // namespace test
} // namespace superquadric
} // namespace pcl
