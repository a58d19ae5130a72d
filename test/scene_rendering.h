/*
 * Test support: scanning a scene given as JSON text.
 */
#pragma once

#include <pcl/superquadric/range_scanner.h>
#include <pcl/superquadric/scene_description.h>

#include <gtest/gtest.h>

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
