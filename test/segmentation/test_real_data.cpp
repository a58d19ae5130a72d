/*
 * Fitting on real Kinect scans (../shared/data/real/mOSD, objects on a table, metres). Skips cleanly when the
 * shared data is absent. Each object (mOSD label / 10 >= 2) is one-sided, noisy and quantised: a robust fit
 * must describe it to within sensor accuracy.
 */
#include <pcl/superquadric/common/cloud_conversion.h>
#include <pcl/superquadric/fitting/superquadric_fitting.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include <cmath>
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

#include <pcl/superquadric/segmentation/segmentation_evaluation.h>
#include <pcl/superquadric/segmentation/superquadric_segmentation.h>

/** Segments an mOSD scan with a 1 cm threshold (Kinect-class clouds in metres; see the README) and scores it:
  * objects = mOSD label / 10, table (labels 1-9) ignored; also the fraction of table pixels given to plane parts. */
struct MOSDOutcome
{
  bool loaded {false};
  HooverResult hoover;
  double table_on_planes {0.0};
  std::size_t parts {0};
};

/** Segments one mOSD scan with distance threshold \a threshold (0: the default, from the noise and the depth
  * quantisation) and scores it. */
MOSDOutcome
segmentMOSD (const std::string &name, double threshold)
{
  MOSDOutcome outcome;
  const std::string path = scanPath (name);
  if (!std::ifstream (path).good ())
    return outcome;
  pcl::PointCloud<pcl::PointXYZL>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZL>);
  EXPECT_EQ (pcl::io::loadPCDFile (path, *cloud), 0);
  SuperquadricSegmentation<pcl::PointXYZL> seg;
  seg.setInputCloud (cloud);
  seg.setDistanceThreshold (threshold);
  std::vector<pcl::PointIndices> clusters;
  std::vector<SuperquadricPart> parts;
  EXPECT_TRUE (seg.segment (clusters, parts));
  outcome.loaded = true;
  outcome.parts = parts.size ();
  std::vector<std::uint32_t> gt (cloud->size ());
  std::size_t table = 0, table_on_planes = 0;
  for (std::size_t i = 0; i < cloud->size (); ++i)
  {
    gt[i] = (*cloud)[i].label;
    if (gt[i] >= 1 && gt[i] <= 9)
    {
      ++table;
      const std::uint32_t l = seg.getLabels ()[i];
      table_on_planes += l > 0 && parts[l - 1].type == PartModelType::PLANE;
    }
  }
  outcome.table_on_planes = table > 0 ? static_cast<double> (table_on_planes) / table : 0.0;
  HooverOptions options;
  options.ignore_labels = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  options.gt_label_map = [] (std::uint32_t l) { return l / 10; };
  std::string error;
  EXPECT_TRUE (evaluateSegmentation (gt, seg.getLabels (), options, outcome.hoover, error)) << error;
  std::cout << "  " << name << " (threshold " << threshold << "): " << parts.size () << " parts; "
            << outcome.hoover.summary () << "; table on planes " << outcome.table_on_planes << "\n";
  return outcome;
}

// The bar: at least 80% of the objects of the five mOSD scans correctly detected (Hoover, T = 0.8, one
// part covering the object), and the table comes out as planes (at least 90% of its pixels on plane parts); with
// the README's setting for real Kinect clouds (-threshold 0.01). With the default threshold the objects' part of
// the bar is checked too; the table's is not met there (learn0: 80% of it on planes) and is only printed.
TEST (RealScanSegmentation, MOSDObjectsDetectedAndTableIsPlanes)
{
  for (const double threshold : {0.01, 0.0})
  {
    std::size_t objects = 0, correct = 0;
    for (const char *name : {"learn0.pcd", "learn17.pcd", "learn25.pcd", "learn33.pcd", "learn40.pcd"})
    {
      const MOSDOutcome outcome = segmentMOSD (name, threshold);
      if (!outcome.loaded)
        GTEST_SKIP () << "shared data not available: " << scanPath (name);
      objects += outcome.hoover.gt_regions;
      correct += outcome.hoover.correct;
      if (threshold > 0.0)
        EXPECT_GE (outcome.table_on_planes, 0.9) << name << " threshold " << threshold;
    }
    std::cout << "  mOSD, threshold " << threshold << ": " << correct << " of " << objects
              << " objects correctly detected\n";
    ASSERT_GT (objects, 0u);
    EXPECT_GE (static_cast<double> (correct), 0.8 * static_cast<double> (objects)) << "threshold " << threshold;
  }
}

#include <pcl/superquadric/segmentation/depth_quantisation.h>

// The mOSD clouds' depth is quantised (Kinect: 1/8-pixel disparity steps): the detection finds it in every scan and
// its step model is the Kinect's, 1/8 px / (f b) with f about 580 px and b about 7.5 cm (0.0029 per metre), within 20%.
TEST (RealScanSegmentation, MOSDDepthIsQuantisedInKinectSteps)
{
  for (const char *name : {"learn0.pcd", "learn17.pcd", "learn25.pcd", "learn33.pcd", "learn40.pcd"})
  {
    const std::string path = scanPath (name);
    if (!std::ifstream (path).good ())
      GTEST_SKIP () << "shared data not available: " << path;
    pcl::PointCloud<pcl::PointXYZ> cloud;
    ASSERT_EQ (pcl::io::loadPCDFile (path, cloud), 0);
    OrganizedPoints grid;
    grid.width = static_cast<int> (cloud.width);
    grid.height = static_cast<int> (cloud.height);
    grid.points.resize (cloud.size ());
    grid.valid.assign (cloud.size (), 0);
    for (std::size_t i = 0; i < cloud.size (); ++i)
      if (std::isfinite (cloud[i].z))
      {
        grid.points[i] = cloud[i].getVector3fMap ().cast<double> ();
        grid.valid[i] = 1;
      }
    const DepthQuantisation q = estimateDepthQuantisation (grid, 0.02); // 2 cm: no depth jump
    std::cout << "  " << name << ": equal-depth pairs " << q.equal_fraction << ", step " << q.coefficient
              << " z^2, " << q.step << " m at the median depth " << q.median_depth << " m\n";
    EXPECT_TRUE (q.quantised) << name;
    EXPECT_NEAR (q.coefficient, 0.125 / (580.0 * 0.075), 0.2 * 0.125 / (580.0 * 0.075)) << name;
  }
}
