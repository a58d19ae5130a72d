/*
 * Fitting on real Kinect scans (../shared/data/real/mOSD, objects on a table, metres). Skips cleanly when the
 * shared data is absent. Each object (mOSD label / 10 >= 2) is one-sided, noisy and quantised: a robust fit
 * must describe it to within sensor accuracy.
 */
#include <pcl/superquadric/cloud_conversion.h>
#include <pcl/superquadric/superquadric_fitting.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include <fstream>
#include <map>

using namespace pcl::superquadric;

#ifndef PCL_SQ_SHARED_DATA_DIR
#define PCL_SQ_SHARED_DATA_DIR ""
#endif

namespace
{
std::string
scanPath (const std::string &name)
{
  return std::string (PCL_SQ_SHARED_DATA_DIR) + "/real/mOSD/learn/" + name;
}
} // namespace

class RealScan : public ::testing::TestWithParam<std::string>
{};

TEST_P (RealScan, RobustFitDescribesEachObjectWithinSensorAccuracy)
{
  const std::string path = scanPath (GetParam ());
  if (!std::ifstream (path).good ())
    GTEST_SKIP () << "shared data not available: " << path;
  pcl::PointCloud<pcl::PointXYZL> cloud;
  ASSERT_EQ (pcl::io::loadPCDFile (path, cloud), 0);
  ASSERT_TRUE (cloud.isOrganized ());
  std::map<std::uint32_t, pcl::Indices> objects;
  for (std::size_t i = 0; i < cloud.size (); ++i)
    if (cloud[i].label >= 20)
      objects[cloud[i].label / 10].push_back (static_cast<pcl::index_t> (i));
  FitOptions options;
  options.robust = true;
  int fitted = 0;
  for (const auto &object : objects)
  {
    const Eigen::Matrix3Xd points = toPointMatrix (cloud, &object.second);
    if (points.cols () < 500)
      continue;
    const FitResult fit = SuperquadricFitter (options).fit (points);
    ASSERT_TRUE (fit.success) << "object " << object.first << ": " << fit.message;
    // Share of the object's points within 5 mm of the surface, and the extent of the part versus the points'.
    int close = 0;
    for (Eigen::Index i = 0; i < points.cols (); ++i)
      close += fit.model.radialDistance (points.col (i)) < 0.005;
    const double share = static_cast<double> (close) / points.cols ();
    const double extent = (points.rowwise ().maxCoeff () - points.rowwise ().minCoeff ()).norm ();
    std::cout << "  " << GetParam () << " object " << object.first << ": " << points.cols () << " points, rms "
              << fit.rms_distance * 1000.0 << " mm, within 5 mm " << 100.0 * share << "%, "
              << fit.model.toString () << "\n";
    EXPECT_GT (share, 0.8) << "object " << object.first;
    EXPECT_LT (fit.model.getSize ().maxCoeff (), extent) << "object " << object.first; // no bloated part
    ++fitted;
  }
  EXPECT_GT (fitted, 0);
}

INSTANTIATE_TEST_SUITE_P (MOSD, RealScan,
                          ::testing::Values ("learn0.pcd", "learn17.pcd", "learn25.pcd", "learn33.pcd",
                                             "learn40.pcd"));
