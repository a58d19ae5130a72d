/*
 * Recover-and-select core (work in progress: quality bars of the segmentation issue not reached yet). What is
 * tested here holds already: bad input is refused with a reason, the table comes out as one plane, isolated
 * box-like and cylindrical objects come out as superquadrics, and the result does not depend on the thread count.
 */
#include <pcl/superquadric/segmentation/part_model_families.h>
#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/segmentation/recover_and_select.h>
#include <pcl/superquadric/simulation/scene_description.h>
#include <pcl/superquadric/segmentation/segmentation_evaluation.h>

#include <pcl/common/io.h>

#include "scene_rendering.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <limits>

using namespace pcl::superquadric;

namespace
{
const std::vector<std::shared_ptr<const PartModelFamily>> kFamilies {std::make_shared<PlaneFamily> (),
                                                                     std::make_shared<SuperquadricFamily> ()};

/** A box and a standing cylinder on a table, ideal parts, light noise. */
ScanResult
twoObjectScan ()
{
  const std::string scene_json = R"({"format": "pcl_superquadric.scene", "version": 1, "units": "mm",
    "boxes": [{"size": [20, 14, 12], "t": [-40, 0, 12], "euler_zyz_deg": [25, 0, 0]}],
    "superquadrics": [{"a": [12, 12, 25], "e": [0.1, 1.0], "t": [45, 10, 25]}],
    "planes": [{"point": [0, 0, 0], "normal": [0, 0, 1]}],
    "noise": {"range_sigma": 0.1}, "seed": 3})";
  SceneDescription scene;
  std::string error;
  EXPECT_TRUE (parseSceneDescription (scene_json, ".", scene, error)) << error;
  ScanResult result;
  EXPECT_TRUE (renderScene (scene, result, error)) << error;
  return result;
}

OrganizedPoints
toGrid (const pcl::PointCloud<pcl::PointXYZL> &cloud)
{
  OrganizedPoints g;
  g.width = static_cast<int> (cloud.width);
  g.height = static_cast<int> (cloud.height);
  for (const auto &p : cloud)
  {
    g.points.emplace_back (p.x, p.y, p.z);
    g.valid.push_back (std::isfinite (p.x) ? 1 : 0);
  }
  return g;
}
} // namespace

TEST (RecoverAndSelect, RefusesBadInput)
{
  RecoverAndSelectResult result;
  std::string error;
  OrganizedPoints empty;
  EXPECT_FALSE (recoverAndSelect (empty, kFamilies, {}, result, error));
  EXPECT_FALSE (error.empty ());
  OrganizedPoints nan_grid;
  nan_grid.width = nan_grid.height = 20;
  nan_grid.points.assign (400, Eigen::Vector3d::Zero ());
  nan_grid.valid.assign (400, 0);
  error.clear ();
  EXPECT_FALSE (recoverAndSelect (nan_grid, kFamilies, {}, result, error));
  EXPECT_NE (error.find ("no valid"), std::string::npos) << error;
  nan_grid.valid.assign (400, 1);
  RecoverAndSelectParameters bad;
  bad.seed_window = 0;
  EXPECT_FALSE (recoverAndSelect (nan_grid, kFamilies, bad, result, error));
  EXPECT_FALSE (recoverAndSelect (nan_grid, {}, {}, result, error));
  OrganizedPoints wrong = nan_grid;
  wrong.points.pop_back ();
  EXPECT_FALSE (recoverAndSelect (wrong, kFamilies, {}, result, error));
  // A sensor pose that is not finite (the final fits' depth prior looks from the origin).
  OrganizedPoints no_pose = nan_grid;
  no_pose.sensor_origin.x () = std::nan ("");
  error.clear ();
  EXPECT_FALSE (recoverAndSelect (no_pose, kFamilies, {}, result, error));
  EXPECT_NE (error.find ("sensor pose"), std::string::npos) << error;
  no_pose = nan_grid;
  no_pose.sensor_axis.z () = std::numeric_limits<double>::infinity ();
  EXPECT_FALSE (recoverAndSelect (no_pose, kFamilies, {}, result, error));
}

TEST (RecoverAndSelect, TableIsOnePlaneAndObjectsAreSuperquadrics)
{
  const ScanResult scan = twoObjectScan ();
  RecoverAndSelectResult result;
  std::string error;
  ASSERT_TRUE (recoverAndSelect (toGrid (scan.cloud), kFamilies, {}, result, error)) << error;
  std::vector<std::uint32_t> gt (scan.cloud.size ());
  std::size_t table_pixels = 0;
  for (std::size_t i = 0; i < scan.cloud.size (); ++i)
  {
    gt[i] = std::isfinite (scan.cloud[i].x) ? scan.cloud[i].label + 1 : 0; // table: label 0 -> region 1
    table_pixels += gt[i] == 1;
  }
  // The table: one plane part holds at least 90% of its pixels.
  std::size_t best_plane = 0;
  int planes_on_table = 0;
  for (const RecoveredPart &part : result.parts)
  {
    std::size_t on_table = 0;
    for (int idx : part.indices)
      on_table += gt[idx] == 1;
    if (part.model->type () == PartModelType::PLANE && on_table > part.indices.size () / 2)
    {
      ++planes_on_table;
      best_plane = std::max (best_plane, on_table);
    }
  }
  EXPECT_EQ (planes_on_table, 1);
  EXPECT_GE (best_plane, 0.9 * table_pixels);
  // Each object is correctly detected (Hoover, T = 0.8) by a superquadric part.
  HooverOptions options;
  options.ignore_labels = {0, 1}; // background and table
  HooverResult hoover;
  ASSERT_TRUE (evaluateSegmentation (gt, result.labels, options, hoover, error)) << error;
  std::cout << "  " << hoover.summary () << "\n";
  EXPECT_EQ (hoover.correct, 2u);
  for (const HooverRegion &r : hoover.machine)
    if (r.classification == HooverClass::CORRECT)
      EXPECT_EQ (result.parts[r.label - 1].model->type (), PartModelType::SUPERQUADRIC);
}

TEST (RecoverAndSelect, GrowingConvergesBeforeTheStageLimit)
{
  // After the first selection a description only takes points it explains at least as well as their current best
  // description (or a poorer family's smaller one: a face of its box), and stops once a stage adds under 1% of its
  // points. So the loop ends by itself: allowing more stages changes nothing.
  const ScanResult scan = twoObjectScan ();
  const OrganizedPoints grid = toGrid (scan.cloud);
  RecoverAndSelectParameters p;
  RecoverAndSelectResult result, longer;
  std::string error;
  ASSERT_TRUE (recoverAndSelect (grid, kFamilies, p, result, error)) << error;
  EXPECT_LT (result.stages, p.max_stages);
  p.max_stages *= 3;
  ASSERT_TRUE (recoverAndSelect (grid, kFamilies, p, longer, error)) << error;
  EXPECT_EQ (longer.stages, result.stages);
  EXPECT_EQ (longer.labels, result.labels);
  RecoverAndSelectParameters bad;
  bad.min_growth_fraction = -0.1;
  EXPECT_FALSE (recoverAndSelect (grid, kFamilies, bad, result, error));
}

TEST (RecoverAndSelect, ReseedingExplainsWhatTheFirstPassLeft)
{
  // A figurine's torso: the description that wins it fits one side and does not reach the other within tau, and the
  // seeds there lost the selection. Seeds placed on what is left unexplained describe it. Superquadrics fitted with
  // the Solina-Bajcsy cost (stretched along the line of sight) leave such sides; the default family's cost leaves
  // fewer on this view (310 unexplained points either way), so the scenario is built with the former.
  const std::vector<std::shared_ptr<const PartModelFamily>> families {
      std::make_shared<PlaneFamily> (), std::make_shared<SuperquadricFamily> (FitOptions ())};
  const ScanResult scan = test::renderSceneText (test::figurineViewScene (), test::sourceDir () + "/data/models");
  const OrganizedPoints grid = toGrid (scan.cloud);
  RecoverAndSelectParameters p;
  std::size_t unexplained[2] = {0, 0}, correct[2] = {0, 0};
  for (int passes = 0; passes < 2; ++passes)
  {
    p.reseed_passes = passes;
    RecoverAndSelectResult result;
    std::string error;
    ASSERT_TRUE (recoverAndSelect (grid, families, p, result, error)) << error;
    std::vector<std::uint32_t> gt (scan.cloud.size ());
    for (std::size_t i = 0; i < scan.cloud.size (); ++i)
    {
      gt[i] = std::isfinite (scan.cloud[i].x) ? scan.cloud[i].label : 0;
      unexplained[passes] += gt[i] != 0 && result.labels[i] == 0;
    }
    HooverOptions options;
    options.min_region_size = 200;
    HooverResult hoover;
    ASSERT_TRUE (evaluateSegmentation (gt, result.labels, options, hoover, error)) << error;
    correct[passes] = hoover.correct;
    std::cout << "  re-seeding passes " << passes << ": " << unexplained[passes] << " figurine points unexplained; "
              << hoover.summary () << "\n";
  }
  EXPECT_LT (unexplained[1], unexplained[0] * 9 / 10); // at least 10% fewer
  EXPECT_GE (correct[1], correct[0]);
  RecoverAndSelectParameters bad;
  bad.reseed_passes = -1;
  RecoverAndSelectResult result;
  std::string error;
  EXPECT_FALSE (recoverAndSelect (grid, kFamilies, bad, result, error));
  bad = RecoverAndSelectParameters ();
  bad.merge_retry_growth = std::nan ("");
  EXPECT_FALSE (recoverAndSelect (grid, kFamilies, bad, result, error));
}

TEST (RecoverAndSelect, CurvedPartsAreNotLeftToPlaneStrips)
{
  // The figurine's torso and limbs are curved (cross-section exponent 0.9-1): a plane seed on them grows into a strip
  // and stops there. A superquadric fitted to the strip together with its whole neighbourhood fails where that
  // reaches across the edges onto the arms and the neck, so the strip used to stay a plane and the rest of the torso
  // unexplained (13% of the figurine's points over these four views). The family switch also fits the strip alone
  // and grows it one stage (6.6%).
  const double radius = 459.627, height = 425.673;
  std::size_t figurine = 0, lost = 0;
  for (int k = 0; k < 4; ++k)
  {
    const double azimuth = (-90.0 + 45.0 * k) * M_PI / 180.0;
    std::string scene = test::figurineViewScene ();
    const std::string old_position = "\"position\": [325.005, 325.005, 425.673]";
    const std::size_t at = scene.find (old_position);
    ASSERT_NE (at, std::string::npos);
    scene.replace (at, old_position.size (),
                   "\"position\": [" + std::to_string (radius * std::cos (azimuth)) + ", " +
                       std::to_string (radius * std::sin (azimuth)) + ", " + std::to_string (height) + "]");
    const ScanResult scan = test::renderSceneText (scene, test::sourceDir () + "/data/models");
    RecoverAndSelectResult result;
    std::string error;
    ASSERT_TRUE (recoverAndSelect (toGrid (scan.cloud), kFamilies, {}, result, error)) << error;
    std::size_t view_figurine = 0, view_lost = 0;
    for (std::size_t i = 0; i < scan.cloud.size (); ++i)
    {
      if (!std::isfinite (scan.cloud[i].x) || scan.cloud[i].label == 0)
        continue; // the table
      ++view_figurine;
      const std::uint32_t l = result.labels[i];
      view_lost += l == 0 || result.parts[l - 1].model->type () == PartModelType::PLANE;
    }
    std::cout << "  view " << k << ": " << view_lost << " of " << view_figurine
              << " figurine points unexplained or on planes\n";
    figurine += view_figurine;
    lost += view_lost;
  }
  EXPECT_LT (static_cast<double> (lost), 0.09 * static_cast<double> (figurine));
}

TEST (RecoverAndSelect, SameResultWhateverTheThreadCount)
{
  const ScanResult scan = twoObjectScan ();
  const OrganizedPoints grid = toGrid (scan.cloud);
  std::vector<std::uint32_t> labels[2];
  std::vector<std::size_t> sizes[2];
  for (int t = 0; t < 2; ++t)
  {
    omp_set_num_threads (t + 1);
    RecoverAndSelectResult result;
    std::string error;
    ASSERT_TRUE (recoverAndSelect (grid, kFamilies, {}, result, error)) << error;
    labels[t] = result.labels;
    for (const auto &part : result.parts)
      sizes[t].push_back (part.indices.size ());
  }
  omp_set_num_threads (omp_get_num_procs ());
  EXPECT_EQ (labels[0], labels[1]);
  EXPECT_EQ (sizes[0], sizes[1]);
}

#include <pcl/superquadric/segmentation/superquadric_segmentation.h>

TEST (SuperquadricSegmentation, RefusesMissingUnorganizedAndEmptyInput)
{
  SuperquadricSegmentation<pcl::PointXYZ> seg;
  std::vector<pcl::PointIndices> clusters;
  std::vector<SuperquadricPart> parts;
  EXPECT_FALSE (seg.segment (clusters, parts)); // no input
  pcl::PointCloud<pcl::PointXYZ>::Ptr flat (new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < 500; ++i)
    flat->push_back (pcl::PointXYZ (0.01f * i, 0.0f, 1.0f));
  seg.setInputCloud (flat);
  EXPECT_FALSE (seg.segment (clusters, parts)); // unorganized
  pcl::PointCloud<pcl::PointXYZ>::Ptr nan_cloud (new pcl::PointCloud<pcl::PointXYZ> (40, 30));
  for (auto &p : *nan_cloud)
    p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN ();
  seg.setInputCloud (nan_cloud);
  EXPECT_FALSE (seg.segment (clusters, parts)); // all NaN
  EXPECT_TRUE (clusters.empty ());
  EXPECT_TRUE (parts.empty ());
}

TEST (SuperquadricSegmentation, ClustersPartsAndLabelsAgree)
{
  const ScanResult scan = twoObjectScan ();
  pcl::PointCloud<pcl::PointXYZRGB>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZRGB>);
  pcl::copyPointCloud (scan.cloud, *cloud);
  SuperquadricSegmentation<pcl::PointXYZRGB> seg;
  seg.setInputCloud (cloud);
  int reports = 0;
  seg.setProgressCallback ([&reports] (const RecoverAndSelectProgress &) { ++reports; });
  std::vector<pcl::PointIndices> clusters;
  std::vector<SuperquadricPart> parts;
  ASSERT_TRUE (seg.segment (clusters, parts));
  EXPECT_GT (reports, 2);
  ASSERT_EQ (clusters.size (), parts.size ());
  ASSERT_EQ (seg.getLabels ().size (), cloud->size ());
  EXPECT_GT (seg.getUsedDistanceThreshold (), 0.0);
  bool has_plane = false, has_superquadric = false;
  for (std::size_t k = 0; k < parts.size (); ++k)
  {
    EXPECT_EQ (parts[k].label, k + 1);
    EXPECT_EQ (parts[k].support, clusters[k].indices.size ());
    for (const pcl::index_t i : clusters[k].indices)
      EXPECT_EQ (seg.getLabels ()[i], parts[k].label);
    has_plane = has_plane || parts[k].type == PartModelType::PLANE;
    has_superquadric = has_superquadric || parts[k].type == PartModelType::SUPERQUADRIC;
  }
  EXPECT_TRUE (has_plane);
  EXPECT_TRUE (has_superquadric);

  // The labelled cloud, as PCL's segmenters give it: the input's layout and pose, the labels of getLabels ().
  cloud->sensor_origin_ = Eigen::Vector4f (0.1f, 0.2f, 0.3f, 0.0f);
  const pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = seg.getLabelledCloud ();
  ASSERT_EQ (labelled->size (), cloud->size ());
  EXPECT_EQ (labelled->width, cloud->width);
  EXPECT_EQ (labelled->height, cloud->height);
  EXPECT_EQ (labelled->sensor_origin_, cloud->sensor_origin_);
  std::size_t labelled_points = 0;
  for (std::size_t i = 0; i < cloud->size (); ++i)
  {
    EXPECT_EQ ((*labelled)[i].label, seg.getLabels ()[i]);
    if (std::isfinite ((*cloud)[i].x))
      EXPECT_EQ ((*labelled)[i].x, (*cloud)[i].x);
    labelled_points += (*labelled)[i].label != 0;
  }
  EXPECT_GT (labelled_points, cloud->size () / 4);
  SuperquadricSegmentation<pcl::PointXYZRGB> fresh;
  EXPECT_TRUE (fresh.getLabelledCloud ()->empty ()); // before segment ()
}
