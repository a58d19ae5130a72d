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
} // namespace test
} // namespace superquadric
} // namespace pcl
