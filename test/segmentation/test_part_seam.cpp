/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * findPartSeams (): where labelled regions of a range image touch, and whether the surface folds outward (one solid)
 * or inward (two solids meeting) across the boundary.
 */
#include <pcl/superquadric/segmentation/part_seam.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace pcl::superquadric;

namespace
{
constexpr int kWidth = 61, kHeight = 41;

/** A range image of two planes meeting along x = 0, seen from the origin along +z: z = 200 + slope |x| (+ step for
  * x >= 0), mm on a 1 mm grid; label 1 left of the fold, 2 right of it (0 on the column \a gap_column, if any). */
pcl::PointCloud<pcl::PointXYZL>
foldScene (double slope, double step = 0.0, int gap_column = -1)
{
  pcl::PointCloud<pcl::PointXYZL> cloud (kWidth, kHeight);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u)
    {
      pcl::PointXYZL &p = cloud.at (u, v);
      const double x = u - kWidth / 2, y = v - kHeight / 2;
      p.x = static_cast<float> (x);
      p.y = static_cast<float> (y);
      p.z = static_cast<float> (200.0 + slope * std::abs (x) + (x >= 0 ? step : 0.0));
      p.label = u == gap_column ? 0u : (x < 0 ? 1u : 2u);
    }
  cloud.sensor_origin_.setZero ();
  return cloud;
}

PartSeam
onlySeam (const pcl::PointCloud<pcl::PointXYZL> &cloud)
{
  std::vector<PartSeam> seams;
  std::string error;
  EXPECT_TRUE (findPartSeams (cloud, 4.0, 3, seams, error)) << error;
  EXPECT_EQ (seams.size (), 1u);
  return seams.empty () ? PartSeam () : seams.front ();
}

const double kSlope15 = std::tan (15.0 * M_PI / 180.0); // each plane tilted 15 degrees: a 30-degree fold
} // namespace

TEST (PartSeam, ARidgeTowardsTheSensorFoldsOutward)
{
  const PartSeam seam = onlySeam (foldScene (kSlope15));
  EXPECT_EQ (seam.label_a, 1u);
  EXPECT_EQ (seam.label_b, 2u);
  EXPECT_EQ (seam.contacts, kHeight); // one touching pair per row
  EXPECT_EQ (seam.measured, kHeight);
  EXPECT_NEAR (seam.fold_deg, 30.0, 0.5);
}

TEST (PartSeam, AValleyFoldsInwardAndAPlaneNotAtAll)
{
  EXPECT_NEAR (onlySeam (foldScene (-kSlope15)).fold_deg, -30.0, 0.5);
  EXPECT_NEAR (onlySeam (foldScene (-std::tan (5.0 * M_PI / 180.0))).fold_deg, -10.0, 0.5);
  EXPECT_NEAR (onlySeam (foldScene (0.0)).fold_deg, 0.0, 0.1);
}

TEST (PartSeam, ADepthStepOrAnUnlabelledColumnIsNoSeam)
{
  std::vector<PartSeam> seams;
  std::string error;
  EXPECT_TRUE (findPartSeams (foldScene (0.0, 20.0), 4.0, 3, seams, error)) << error;
  EXPECT_TRUE (seams.empty ());
  EXPECT_TRUE (findPartSeams (foldScene (0.0, 0.0, kWidth / 2), 4.0, 3, seams, error)) << error;
  EXPECT_TRUE (seams.empty ());
  // NaN points are skipped, never a seam.
  pcl::PointCloud<pcl::PointXYZL> holes = foldScene (kSlope15);
  for (int v = 0; v < kHeight; ++v)
    holes.at (kWidth / 2, v).x = std::numeric_limits<float>::quiet_NaN ();
  EXPECT_TRUE (findPartSeams (holes, 4.0, 3, seams, error)) << error;
  EXPECT_TRUE (seams.empty ());
}

TEST (PartSeam, RefusesBadInput)
{
  std::vector<PartSeam> seams (1);
  std::string error;
  pcl::PointCloud<pcl::PointXYZL> flat = foldScene (0.0);
  flat.width = static_cast<std::uint32_t> (flat.size ());
  flat.height = 1;
  EXPECT_FALSE (findPartSeams (flat, 4.0, 3, seams, error));
  EXPECT_NE (error.find ("organized"), std::string::npos) << error;
  EXPECT_TRUE (seams.empty ());
  const pcl::PointCloud<pcl::PointXYZL> cloud = foldScene (0.0);
  for (const double gap : {0.0, -1.0, std::nan (""), std::numeric_limits<double>::infinity ()})
  {
    seams.resize (1);
    EXPECT_FALSE (findPartSeams (cloud, gap, 3, seams, error)) << gap;
    EXPECT_TRUE (seams.empty ());
  }
  EXPECT_FALSE (findPartSeams (cloud, 4.0, 0, seams, error));
  pcl::PointCloud<pcl::PointXYZL> lost = cloud;
  lost.sensor_origin_.x () = std::numeric_limits<float>::quiet_NaN ();
  EXPECT_FALSE (findPartSeams (lost, 4.0, 3, seams, error));
  EXPECT_NE (error.find ("VIEWPOINT"), std::string::npos) << error;
  // Empty and all-NaN clouds: nothing touches.
  pcl::PointCloud<pcl::PointXYZL> nan = cloud;
  for (auto &p : nan)
    p.z = std::numeric_limits<float>::quiet_NaN ();
  EXPECT_TRUE (findPartSeams (nan, 4.0, 3, seams, error)) << error;
  EXPECT_TRUE (seams.empty ());
}
