/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * groupAdjacentParts () and the recognition of a part the segmentation split (setPartGrouping).
 */
#include <pcl/superquadric/recognition/interpretation_tree_recognition.h>
#include <pcl/superquadric/recognition/interpretation_tree_search.h>
#include <pcl/superquadric/recognition/object_model_from_fit.h>
#include <pcl/superquadric/segmentation/part_model_families.h>
#include <pcl/superquadric/segmentation/part_seam.h>
#include <pcl/superquadric/recognition/recognition_io.h>
#include <pcl/superquadric/recognition/scene_part_grouping.h>

#include "scene_rendering.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

using namespace pcl::superquadric;
using namespace pcl::superquadric::test;

namespace
{
// A lying rounded cylinder (the part to be split), and a small cube standing on a large one (two parts that touch
// and must stay apart), on a table; mm, sensor noise 0.05 mm.
const char *kScene = R"({"format": "pcl_superquadric.scene", "version": 1, "units": "mm", "seed": 3,
  "noise": {"range_sigma": 0.05},
  "superquadrics": [
    {"a": [12, 12, 30], "e": [0.3, 1.0], "t": [-40, 0, 12], "euler_zyz_deg": [0, 90, 0]},
    {"a": [15, 15, 15], "e": [0.1, 0.1], "t": [40, 0, 15]},
    {"a": [8, 8, 8], "e": [0.1, 0.1], "t": [40, 0, 38]}],
  "planes": [{"normal": [0, 0, 1], "point": [0, 0, 0]}],
  "sensor": {"width": 300, "height": 300, "fov_deg": 40, "look_at": [10, 0, 10], "position": [0, -220, 180],
             "up": [0, 0, 1]}})";

constexpr std::uint32_t kSplitLabel = 4; // the cylinder's half at world x < -40

struct SplitScene
{
  pcl::PointCloud<pcl::PointXYZL> cloud;
  std::vector<SuperquadricPart> parts; // fitted to each labelled region, as a segmenter would give them
  Superquadric cylinder;               // the truth
  std::uint32_t cylinder_label {0}, cube_label {0}, small_cube_label {0};
};

std::vector<SuperquadricPart>
fitRegions (const pcl::PointCloud<pcl::PointXYZL> &cloud);

/** Scans kScene, splits the cylinder's pixels in two labels and fits every region with the segmenter's family. */
SplitScene
makeSplitScene ()
{
  SplitScene scene;
  const ScanResult scan = renderSceneText (kScene, ".");
  scene.cloud = scan.cloud;
  for (const SuperquadricPart &p : scan.parts)
  {
    const double x = p.model.getTranslation ().x ();
    if (x < 0.0)
    {
      scene.cylinder_label = p.label;
      scene.cylinder = p.model;
    }
    else if (p.model.getTranslation ().z () < 32.0)
      scene.cube_label = p.label;
    else
      scene.small_cube_label = p.label;
  }
  EXPECT_TRUE (scene.cylinder_label && scene.cube_label && scene.small_cube_label);
  for (auto &p : scene.cloud)
    if (std::isfinite (p.x) && p.label == scene.cylinder_label && p.x < -40.0f)
      p.label = kSplitLabel;
  scene.parts = fitRegions (scene.cloud);
  return scene;
}

/** Every labelled region of \a cloud fitted with the segmenter's family, as a segmenter would give the parts. */
std::vector<SuperquadricPart>
fitRegions (const pcl::PointCloud<pcl::PointXYZL> &cloud)
{
  std::map<std::uint32_t, std::vector<Eigen::Vector3d>> regions;
  for (const auto &p : cloud)
    if (std::isfinite (p.x) && p.label != 0)
      regions[p.label].push_back (p.getVector3fMap ().cast<double> ());
  std::vector<SuperquadricPart> parts;
  const SuperquadricFamily family;
  const Eigen::Vector3d view = cloud.sensor_origin_.head<3> ().cast<double> ();
  for (const auto &region : regions)
  {
    Eigen::Matrix3Xd points (3, static_cast<Eigen::Index> (region.second.size ()));
    for (std::size_t i = 0; i < region.second.size (); ++i)
      points.col (static_cast<Eigen::Index> (i)) = region.second[i];
    std::unique_ptr<PartModel> model;
    if (const auto coarse = family.fit (points, nullptr))
      model = family.refine (points, *coarse, view);
    EXPECT_TRUE (model) << "label " << region.first;
    if (!model)
      continue;
    SuperquadricPart part = model->toPart ();
    part.label = region.first;
    part.support = static_cast<std::uint32_t> (points.cols ());
    double sum = 0.0;
    for (Eigen::Index i = 0; i < points.cols (); ++i)
      sum += std::pow (model->distance (points.col (i)), 2);
    part.fit_error = static_cast<float> (std::sqrt (sum / static_cast<double> (points.cols ())));
    parts.push_back (part);
  }
  return parts;
}

const SplitScene &
splitScene ()
{
  static const SplitScene scene = makeSplitScene ();
  return scene;
}

Eigen::Vector3d
sortedSize (const Superquadric &s)
{
  Eigen::Vector3d a = s.getSize ();
  std::sort (a.data (), a.data () + 3);
  return a;
}

bool
hasGroup (const std::vector<ScenePartGroup> &groups, std::vector<std::uint32_t> members)
{
  std::sort (members.begin (), members.end ());
  return std::any_of (groups.begin (), groups.end (), [&] (const ScenePartGroup &g) { return g.members == members; });
}
} // namespace

TEST (PartGrouping, GroupsThePiecesOfOnePartAndNotTwoParts)
{
  const SplitScene &scene = splitScene ();
  ASSERT_EQ (scene.parts.size (), 4u);
  std::vector<ScenePartGroup> groups;
  std::string error;
  ASSERT_TRUE (groupAdjacentParts (scene.cloud, scene.parts, PartGroupingOptions (), groups, error)) << error;
  ASSERT_TRUE (hasGroup (groups, {scene.cylinder_label, kSplitLabel}));
  EXPECT_FALSE (hasGroup (groups, {scene.cube_label, scene.small_cube_label}));
  EXPECT_EQ (groups.size (), 1u);
  for (const ScenePartGroup &g : groups)
  {
    EXPECT_LE (g.rms, PartGroupingOptions ().max_rms_ratio * g.members_rms);
    // The one superquadric is the whole cylinder, not a half of it.
    const Eigen::Vector3d a = sortedSize (g.part.model), truth = sortedSize (scene.cylinder);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR (a[k], truth[k], 0.15 * truth[k]) << "semi-axis " << k << ": " << a.transpose ();
    EXPECT_LT ((g.part.model.getTranslation () - scene.cylinder.getTranslation ()).norm (), 3.0);
  }

  // The two cubes do touch, and the small cube's sides meet the large one's top in a concave fold: with any ratio
  // that fold alone keeps them apart, while the cylinder's halves meet smoothly.
  PartGroupingOptions loose;
  loose.max_rms_ratio = 100.0;
  loose.max_members = 2;
  ASSERT_TRUE (groupAdjacentParts (scene.cloud, scene.parts, loose, groups, error)) << error;
  EXPECT_FALSE (hasGroup (groups, {scene.cube_label, scene.small_cube_label}));
  EXPECT_TRUE (hasGroup (groups, {scene.cylinder_label, kSplitLabel}));
  // Without the fold check only the ratio keeps them apart: at 100 they are grouped (so the first check above is
  // about the ratio, not the contact).
  loose.max_concave_fold_deg = 180.0;
  ASSERT_TRUE (groupAdjacentParts (scene.cloud, scene.parts, loose, groups, error)) << error;
  EXPECT_TRUE (hasGroup (groups, {scene.cube_label, scene.small_cube_label}));
}

TEST (PartGrouping, ThePiecesOfOnePartMeetSmoothlyTwoSolidsInAFold)
{
  const SplitScene &scene = splitScene ();
  std::vector<PartSeam> seams;
  std::string error;
  ASSERT_TRUE (findPartSeams (scene.cloud, 3.0, 3, seams, error)) << error; // about 4 pixel spacings
  const auto fold = [&] (std::uint32_t a, std::uint32_t b) {
    for (const PartSeam &s : seams)
      if (s.label_a == std::min (a, b) && s.label_b == std::max (a, b))
        return s.fold_deg;
    ADD_FAILURE () << "no seam between " << a << " and " << b;
    return 0.0;
  };
  // The cylinder cut across its axis: smooth. The small cube on the large one: the 90-degree inner edge.
  EXPECT_LT (std::abs (fold (scene.cylinder_label, kSplitLabel)), 5.0);
  EXPECT_LT (fold (scene.cube_label, scene.small_cube_label), -45.0);
}

TEST (PartGrouping, TheFacesOfABoxMeetInARidgeAndAreNotGrouped)
{
  // The large cube's top face and its sides as two parts (as two planes of a segmentation): one solid, but a crease
  // of 90 degrees, not a smooth surface cut in two. Grouping rejoins pieces of smooth parts only: a group across
  // such a ridge is what turned two faces of a clutter box into a figurine's torso.
  const SplitScene &scene = splitScene ();
  pcl::PointCloud<pcl::PointXYZL> cloud = scene.cloud;
  constexpr std::uint32_t kTopLabel = 9;
  std::size_t top = 0;
  for (auto &p : cloud)
    if (std::isfinite (p.x) && p.label == scene.cube_label && p.z > 29.5f)
    {
      p.label = kTopLabel;
      ++top;
    }
  ASSERT_GT (top, 200u);
  const std::vector<SuperquadricPart> parts = fitRegions (cloud);
  std::vector<PartSeam> seams;
  std::string error;
  ASSERT_TRUE (findPartSeams (cloud, 3.0, 3, seams, error)) << error;
  const auto seam = std::find_if (seams.begin (), seams.end (), [&] (const PartSeam &s) {
    return s.label_a == std::min (scene.cube_label, kTopLabel) && s.label_b == std::max (scene.cube_label, kTopLabel);
  });
  ASSERT_NE (seam, seams.end ());
  EXPECT_GT (seam->fold_deg, 60.0);

  PartGroupingOptions loose;
  loose.max_rms_ratio = 100.0;
  loose.max_members = 2;
  std::vector<ScenePartGroup> groups;
  ASSERT_TRUE (groupAdjacentParts (cloud, parts, loose, groups, error)) << error;
  EXPECT_FALSE (hasGroup (groups, {scene.cube_label, kTopLabel}));
  EXPECT_TRUE (hasGroup (groups, {scene.cylinder_label, kSplitLabel}));
  // Without the ridge check the ratio alone decides: at 100 the faces are grouped.
  loose.max_convex_fold_deg = 180.0;
  ASSERT_TRUE (groupAdjacentParts (cloud, parts, loose, groups, error)) << error;
  EXPECT_TRUE (hasGroup (groups, {scene.cube_label, kTopLabel}));
}

TEST (PartGrouping, SameGroupsWhateverTheThreadCount)
{
  const SplitScene &scene = splitScene ();
  PartGroupingOptions options;
  options.max_rms_ratio = 100.0; // every touching pair: more work to share out
  options.max_concave_fold_deg = 180.0;
  std::vector<std::vector<ScenePartGroup>> results;
  const int threads = omp_get_max_threads ();
  for (const int n : {1, 2})
  {
    omp_set_num_threads (n);
    std::vector<ScenePartGroup> groups;
    std::string error;
    EXPECT_TRUE (groupAdjacentParts (scene.cloud, scene.parts, options, groups, error)) << error;
    results.push_back (groups);
  }
  omp_set_num_threads (threads);
  ASSERT_EQ (results[0].size (), results[1].size ());
  ASSERT_EQ (results[0].size (), 2u);
  for (std::size_t i = 0; i < results[0].size (); ++i)
  {
    EXPECT_EQ (results[0][i].members, results[1][i].members);
    EXPECT_EQ (results[0][i].part.model.toParameters (), results[1][i].part.model.toParameters ());
  }
}

TEST (PartGrouping, RefusesBadInput)
{
  const SplitScene &scene = splitScene ();
  std::vector<ScenePartGroup> groups (1);
  std::string error;
  // Unorganized.
  pcl::PointCloud<pcl::PointXYZL> flat = scene.cloud;
  flat.width = static_cast<std::uint32_t> (flat.size ());
  flat.height = 1;
  EXPECT_FALSE (groupAdjacentParts (flat, scene.parts, PartGroupingOptions (), groups, error));
  EXPECT_NE (error.find ("organized"), std::string::npos) << error;
  EXPECT_TRUE (groups.empty ());
  // Absurd options.
  for (auto change : std::vector<void (*) (PartGroupingOptions &)> {
           [] (PartGroupingOptions &o) { o.max_rms_ratio = 0.0; },
           [] (PartGroupingOptions &o) { o.max_rms_ratio = std::nan (""); },
           [] (PartGroupingOptions &o) { o.max_gap_factor = -1.0; },
           [] (PartGroupingOptions &o) { o.max_gap_factor = INFINITY; },
           [] (PartGroupingOptions &o) { o.min_rms = -0.1; },
           [] (PartGroupingOptions &o) { o.min_contact = 0; },
           [] (PartGroupingOptions &o) { o.min_region_points = 0; },
           [] (PartGroupingOptions &o) { o.max_members = 1; },
           [] (PartGroupingOptions &o) { o.max_candidates = 0; },
           [] (PartGroupingOptions &o) { o.max_concave_fold_deg = -1.0; },
           [] (PartGroupingOptions &o) { o.max_concave_fold_deg = NAN; },
           [] (PartGroupingOptions &o) { o.max_convex_fold_deg = -1.0; },
           [] (PartGroupingOptions &o) { o.max_convex_fold_deg = NAN; },
           [] (PartGroupingOptions &o) { o.seam_band = 0; }})
  {
    PartGroupingOptions options;
    change (options);
    error.clear ();
    groups.resize (1);
    EXPECT_FALSE (groupAdjacentParts (scene.cloud, scene.parts, options, groups, error));
    EXPECT_FALSE (error.empty ());
    EXPECT_TRUE (groups.empty ());
  }
  // Non-finite sensor pose.
  pcl::PointCloud<pcl::PointXYZL> lost = scene.cloud;
  lost.sensor_origin_[0] = NAN;
  EXPECT_FALSE (groupAdjacentParts (lost, scene.parts, PartGroupingOptions (), groups, error));
  // All NaN, no parts, unknown labels: nothing to group, no error.
  pcl::PointCloud<pcl::PointXYZL> empty = scene.cloud;
  for (auto &p : empty)
    p.x = p.y = p.z = NAN;
  EXPECT_TRUE (groupAdjacentParts (empty, scene.parts, PartGroupingOptions (), groups, error)) << error;
  EXPECT_TRUE (groups.empty ());
  EXPECT_TRUE (groupAdjacentParts (scene.cloud, {}, PartGroupingOptions (), groups, error)) << error;
  EXPECT_TRUE (groups.empty ());
}

TEST (PartGrouping, RecognitionMatchesTheSplitPartAsOne)
{
  const SplitScene &scene = splitScene ();
  SinglePartModelOptions options;
  options.units = "mm";
  options.size_margin = 0.1;
  ObjectModel model;
  std::string error;
  ASSERT_TRUE (makeSinglePartModel (scene.cylinder, 0.1, options, model, error)) << error;

  const auto recognise = [&] (bool group, std::vector<RecognitionHypothesis> &detections) {
    InterpretationTreeRecognition recognition;
    recognition.setObjectModels ({model});
    recognition.setSceneParts (scene.parts);
    recognition.setInputCloud (pcl::PointCloud<pcl::PointXYZL>::ConstPtr (new pcl::PointCloud<pcl::PointXYZL> (scene.cloud)));
    recognition.setPartGrouping (group);
    EXPECT_TRUE (recognition.recognize (detections));
    return recognition.getPartGroups ().size ();
  };
  // Either half alone is too short for the model's part (their one-sided fits reach past the cut: 0.7 and 0.8 times
  // the cylinder's length).
  std::vector<RecognitionHypothesis> detections;
  EXPECT_EQ (recognise (false, detections), 0u);
  EXPECT_TRUE (detections.empty ());


  EXPECT_EQ (recognise (true, detections), 1u);
  ASSERT_EQ (detections.size (), 1u);
  const PartMatch &match = detections[0].matches[0];
  ASSERT_TRUE (match.scene_label);
  const std::vector<std::uint32_t> both = {std::min (scene.cylinder_label, kSplitLabel),
                                           std::max (scene.cylinder_label, kSplitLabel)};
  EXPECT_EQ (match.scene_labels, both);
  EXPECT_EQ (*match.scene_label, both[0]);
  EXPECT_LT ((detections[0].parts[0].getTranslation () - scene.cylinder.getTranslation ()).norm (), 3.0);
  // The detections file lists the group's members.
  const nlohmann::json json = nlohmann::json::parse (detectionsToJson (detections));
  const auto &m = json["detections"][0]["matches"][0];
  EXPECT_EQ (m["scene_part"].get<std::uint32_t> (), both[0]);
  EXPECT_EQ (m["scene_parts"].get<std::vector<std::uint32_t>> (), both);
}

TEST (PartGrouping, AGroupAndItsMembersAreNeverClaimedTwice)
{
  // A model loose enough to match a half, the whole cylinder or a cube: every detection claims its own parts, a group never together with one of its members.
  const SplitScene &scene = splitScene ();
  SinglePartModelOptions options;
  options.units = "mm";
  options.size_margin = 3.0;
  options.shape_margin = 2.0;
  ObjectModel model;
  std::string error;
  ASSERT_TRUE (makeSinglePartModel (scene.cylinder, 2.0, options, model, error)) << error;
  InterpretationTreeRecognition recognition;
  recognition.setObjectModels ({model});
  recognition.setSceneParts (scene.parts);
  recognition.setInputCloud (pcl::PointCloud<pcl::PointXYZL>::ConstPtr (new pcl::PointCloud<pcl::PointXYZL> (scene.cloud)));
  recognition.setPartGrouping (true);
  PartGroupingOptions grouping;
  grouping.max_rms_ratio = 100.0;
  grouping.max_concave_fold_deg = 180.0; // the two cubes grouped too
  recognition.setPartGroupingOptions (grouping);
  std::vector<RecognitionHypothesis> detections;
  ASSERT_TRUE (recognition.recognize (detections));
  EXPECT_EQ (recognition.getPartGroups ().size (), 2u); // the cylinder's halves, the two cubes
  ASSERT_GE (detections.size (), 2u);
  std::set<std::uint32_t> claimed;
  for (const RecognitionHypothesis &h : detections)
    for (const PartMatch &m : h.matches)
      for (const std::uint32_t label : m.scene_labels)
        EXPECT_TRUE (claimed.insert (label).second) << "scene part " << label << " claimed twice";
}

TEST (PartGrouping, SearchRefusesBadMembers)
{
  const SplitScene &scene = splitScene ();
  InterpretationTreeSearch search;
  search.setSceneParts (scene.parts);
  const auto identity = search.getPartMembers ();
  ASSERT_EQ (identity.size (), scene.parts.size ());
  EXPECT_FALSE (search.setPartMembers ({{0}}));                   // wrong size
  EXPECT_FALSE (search.setPartMembers ({{0}, {1}, {}, {3}}));     // empty
  EXPECT_FALSE (search.setPartMembers ({{0}, {1}, {2}, {0, 9}})); // out of range
  EXPECT_EQ (search.getPartMembers (), identity);
  EXPECT_TRUE (search.setPartMembers ({{0}, {1}, {2}, {0, 1}}));
}
