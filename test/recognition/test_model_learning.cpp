/*
 * Learning a model's constraints from labelled examples (ModelLearning): synthetic examples whose recovered parts
 * are known superquadrics with a known spread, the assignment rule, margins, trimming, unseen parts, P, E and D_i,
 * determinism, bad input.
 */
#include "test_paths.h"

#include <pcl/superquadric/recognition/interpretation_tree_recognition.h>
#include <pcl/superquadric/recognition/model_learning.h>
#include <pcl/superquadric/recognition/part_match_constraints.h>
#include <pcl/superquadric/common/surface_sampling.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace sq = pcl::superquadric;
using Eigen::Vector3d;

namespace
{
// A body with an arm on top and a leg below; the leg is never seen in the examples.
const char *const kModel = R"({
  "format": "pcl_superquadric.object_model", "version": 1, "name": "toy", "units": "mm",
  "parts": [{"name": "body", "a": [10, 8, 15], "e": [0.5, 0.5]},
            {"name": "arm",  "a": [4, 4, 12],  "e": [0.3, 1.0]},
            {"name": "leg",  "a": [5, 5, 14],  "e": [0.3, 1.0]}],
  "central_part": "body",
  "joints": [{"parent": "body", "child": "arm", "r_parent": [0, 0, 15], "r_child": [0, 0, -12], "type": "flexible"},
             {"parent": "body", "child": "leg", "r_parent": [0, 0, -15], "r_child": [0, 0, 14], "type": "flexible"}],
  "search_order": ["body", "arm", "leg"],
  "constraints": {"body": {"volume": [100, 100000], "size": [[1, 100], [1, 100], [1, 100]]},
                  "arm": {"volume": [50, 50000], "distance": [{"to": "body", "range": [1, 100]}]},
                  "leg": {"volume": [123, 4567], "distance": [{"to": "body", "range": [11, 22]}]}},
  "verification": {"min_real_matches": 2, "max_fit_error": 2.5, "max_pole_displacement": {"arm": 7}}
})";

sq::ObjectModel
toyModel ()
{
  sq::ObjectModel model;
  std::string error;
  EXPECT_TRUE (sq::parseObjectModel (kModel, model, error)) << error;
  return model;
}

/** One example: body and arm posed by forward kinematics, each scaled by its own factor in [1 - spread, 1 + spread],
  * recovered exactly as sampled (labels 1 body, 2 arm), 300 surface points each. */
sq::LearningExample
toyExample (const sq::ObjectModel &model, std::mt19937 &rng, double spread, std::vector<sq::Superquadric> *truth = nullptr)
{
  std::uniform_real_distribution<double> unit (-1.0, 1.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity ();
  pose.translation () = Vector3d (unit (rng) * 50, unit (rng) * 50, 100);
  pose.linear () = Eigen::AngleAxisd (unit (rng) * M_PI, Vector3d::UnitZ ()).toRotationMatrix ();
  sq::JointAngles angles;
  angles["arm"] = Vector3d (unit (rng) * M_PI, 0.4 + 0.3 * unit (rng), 0.0);
  const std::vector<sq::Superquadric> posed = sq::forwardKinematics (model, pose, angles);
  sq::LearningExample example;
  pcl::PointCloud<pcl::PointXYZL>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZL>);
  for (int p = 0; p < 2; ++p)
  {
    sq::Superquadric s = posed[p];
    s.setSize (s.getSize () * (1.0 + spread * unit (rng)));
    sq::SuperquadricPart part;
    part.model = s;
    part.label = static_cast<std::uint32_t> (p + 1);
    example.parts.push_back (part);
    if (truth)
      truth->push_back (s);
    for (const auto &sample : sq::sampleSurfaceUniform (s, 300, static_cast<std::uint32_t> (rng ())))
    {
      pcl::PointXYZL q;
      q.x = static_cast<float> (sample.point.x ());
      q.y = static_cast<float> (sample.point.y ());
      q.z = static_cast<float> (sample.point.z ());
      q.label = part.label;
      cloud->push_back (q);
      example.truth.push_back (p);
    }
  }
  example.cloud = cloud;
  return example;
}

std::vector<sq::LearningExample>
toyExamples (const sq::ObjectModel &model, int count, double spread, unsigned seed)
{
  std::mt19937 rng (seed);
  std::vector<sq::LearningExample> examples;
  for (int i = 0; i < count; ++i)
    examples.push_back (toyExample (model, rng, spread));
  return examples;
}

/** The recognition of \a model in \a example's parts, verified on its points, with the score threshold off. */
sq::InterpretationTreeRecognition
withoutScoreThreshold (const sq::ObjectModel &model, const sq::LearningExample &example)
{
  sq::InterpretationTreeRecognition recognition;
  recognition.setObjectModels ({model});
  recognition.setSceneParts (example.parts);
  recognition.setInputCloud (example.cloud);
  sq::VerificationOptions no_score;
  no_score.score_margin = 1.0;
  recognition.setVerificationOptions (no_score);
  return recognition;
}

/** An example whose points are given directly: labels (recovered part) and truth per point. */
sq::LearningExample
handExample (const std::vector<std::pair<std::uint32_t, int>> &points, const std::vector<sq::SuperquadricPart> &parts)
{
  sq::LearningExample e;
  pcl::PointCloud<pcl::PointXYZL>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZL>);
  for (std::size_t i = 0; i < points.size (); ++i)
  {
    pcl::PointXYZL q;
    q.x = static_cast<float> (i);
    q.y = 0.0f;
    q.z = 0.0f;
    q.label = points[i].first;
    cloud->push_back (q);
    e.truth.push_back (points[i].second);
  }
  e.cloud = cloud;
  e.parts = parts;
  return e;
}

sq::SuperquadricPart
part (std::uint32_t label, double size = 5.0)
{
  sq::SuperquadricPart p;
  p.model = sq::Superquadric (Vector3d (size, size, 2 * size), 0.5, 0.5);
  p.label = label;
  return p;
}

/** n points of recovered label \a label and model part \a truth. */
void
add (std::vector<std::pair<std::uint32_t, int>> &points, int n, std::uint32_t label, int truth)
{
  for (int i = 0; i < n; ++i)
    points.emplace_back (label, truth);
}

const sq::LearnedQuantity *
quantity (const sq::LearningReport &report, const std::string &part, const std::string &what)
{
  for (const auto &p : report.parts)
    if (p.part == part)
      for (const auto &q : p.quantities)
        if (q.what == what)
          return &q;
  return nullptr;
}
} // namespace

TEST (ModelLearning, TruthFromScannerLabels)
{
  const std::vector<std::uint32_t> labels {0, 1, 3, 10, 11, 101, 103, 200001, 100001};
  EXPECT_EQ (sq::truthFromScannerLabels (labels, 0, 10), (std::vector<int> {-1, 0, 2, 9, -1, -1, -1, -1, -1}));
  EXPECT_EQ (sq::truthFromScannerLabels (labels, 1, 10), (std::vector<int> {-1, -1, -1, -1, -1, 0, 2, -1, -1}));
  EXPECT_EQ (sq::truthFromScannerLabels (labels, 1, 2), (std::vector<int> {-1, -1, -1, -1, -1, 0, -1, -1, -1}));
}

TEST (ModelLearning, AssignmentRule)
{
  sq::ModelLearning learning;
  learning.setInputModel (toyModel ());
  sq::LearningOptions no_offset_test;
  no_offset_test.max_centre_offset = 0.0; // the points here lie on a line away from the parts' centres
  learning.setOptions (no_offset_test);
  std::vector<std::pair<std::uint32_t, int>> points;
  add (points, 60, 1, 0); add (points, 40, 1, 1);                        // 60% body -> body
  add (points, 40, 2, 1); add (points, 35, 2, 0); add (points, 25, 2, -1); // 40% arm: below 0.5 -> none
  add (points, 10, 3, 1);                                                // all arm, but only 10 points -> none
  add (points, 30, 4, 1);                                                // a plane -> none
  add (points, 30, 5, 1); add (points, 30, 5, 2);                        // a tie: the lower part index
  add (points, 20, 6, -1);                                               // background only -> none
  std::vector<sq::SuperquadricPart> parts {part (1), part (2), part (3), part (4), part (5), part (6)};
  parts[3].type = sq::PartModelType::PLANE;
  std::vector<int> assignment;
  ASSERT_TRUE (learning.assign (handExample (points, parts), assignment));
  EXPECT_EQ (assignment, (std::vector<int> {0, -1, -1, -1, 1, -1}));

  sq::LearningOptions options = no_offset_test;
  options.min_overlap = 0.4;
  options.min_points = 5;
  learning.setOptions (options);
  ASSERT_TRUE (learning.assign (handExample (points, parts), assignment));
  EXPECT_EQ (assignment, (std::vector<int> {0, 1, 1, -1, 1, -1}));
}

TEST (ModelLearning, AssignmentIgnoresPartsCentredFarFromTheirPoints)
{
  const sq::ObjectModel model = toyModel ();
  sq::ModelLearning learning;
  learning.setInputModel (model);
  std::mt19937 rng (23);
  sq::LearningExample example = toyExample (model, rng, 0.0);
  std::vector<int> assignment;
  ASSERT_TRUE (learning.assign (example, assignment));
  EXPECT_EQ (assignment, (std::vector<int> {0, 1}));
  // The arm's superquadric moved 1 m away from its points (a wild fit): ignored (default offset 2 RMS radii).
  example.parts[1].model.setTranslation (example.parts[1].model.getTranslation () + Vector3d (1000, 0, 0));
  ASSERT_TRUE (learning.assign (example, assignment));
  EXPECT_EQ (assignment, (std::vector<int> {0, -1}));
  sq::ObjectModel learned;
  sq::LearningReport report;
  ASSERT_TRUE (learning.learn ({example}, learned, report));
  EXPECT_EQ (report.parts[1].recovered, 0);
  EXPECT_EQ (report.parts[1].off_centre, 1);
  sq::LearningOptions options;
  options.max_centre_offset = 0.0;
  learning.setOptions (options);
  ASSERT_TRUE (learning.assign (example, assignment));
  EXPECT_EQ (assignment, (std::vector<int> {0, 1}));
}

TEST (ModelLearning, RepresentativeIsTheLargestOverlapOthersAreExtra)
{
  const sq::ObjectModel model = toyModel ();
  sq::ModelLearning learning;
  learning.setInputModel (model);
  sq::LearningOptions options;
  options.min_observations = 1;
  options.learn_verification = false;
  options.margin = 0.0;
  options.max_centre_offset = 0.0; // hand-made points on a line
  learning.setOptions (options);
  std::vector<std::pair<std::uint32_t, int>> points;
  add (points, 50, 1, 0); // body, small part
  add (points, 80, 2, 0); // body, big part: the representative
  std::vector<sq::SuperquadricPart> parts {part (1, 3.0), part (2, 6.0)};
  sq::ObjectModel learned;
  sq::LearningReport report;
  ASSERT_TRUE (learning.learn ({handExample (points, parts)}, learned, report));
  EXPECT_EQ (report.parts[0].recovered, 1);
  EXPECT_EQ (report.parts[0].extra, 1);
  EXPECT_EQ (report.parts[0].off_centre, 0);
  const double v = parts[1].model.volume ();
  ASSERT_TRUE (learned.constraints.at ("body").volume);
  EXPECT_NEAR (learned.constraints.at ("body").volume->min, v, 1e-3 * v);
  EXPECT_NEAR (learned.constraints.at ("body").volume->max, v, 1e-3 * v);
  EXPECT_EQ (report.recovered_per_example, std::vector<int> {1});
}

TEST (ModelLearning, IntervalsContainEveryObservationWithTheMargin)
{
  const sq::ObjectModel model = toyModel ();
  sq::ModelLearning learning;
  learning.setInputModel (model);
  sq::LearningOptions options;
  options.trim = 0.0;
  options.outlier_factor = 0.0;
  options.margin = 0.25;
  learning.setOptions (options);
  std::mt19937 rng (7);
  std::vector<sq::LearningExample> examples;
  std::vector<std::vector<sq::Superquadric>> truth (12);
  for (int i = 0; i < 12; ++i)
    examples.push_back (toyExample (model, rng, 0.15, &truth[i]));
  sq::ObjectModel learned;
  sq::LearningReport report;
  ASSERT_TRUE (learning.learn (examples, learned, report));

  // Observed extremes, computed here from the known superquadrics.
  double vmin[2] = {1e300, 1e300}, vmax[2] = {0, 0}, amin[3] = {1e300, 1e300, 1e300}, amax[3] = {0, 0, 0};
  double dmin = 1e300, dmax = 0;
  for (const auto &t : truth)
  {
    for (int p = 0; p < 2; ++p)
    {
      vmin[p] = std::min (vmin[p], t[p].volume ());
      vmax[p] = std::max (vmax[p], t[p].volume ());
    }
    const sq::InertiaOrderedDescriptor d = sq::inertiaOrderedDescriptor (t[0]);
    for (int l = 0; l < 3; ++l)
    {
      amin[l] = std::min (amin[l], d.size[l]);
      amax[l] = std::max (amax[l], d.size[l]);
    }
    const double dist = (t[0].getTranslation () - t[1].getTranslation ()).norm ();
    dmin = std::min (dmin, dist);
    dmax = std::max (dmax, dist);
  }
  const auto check = [&options] (const std::optional<sq::Interval> &i, double lo, double hi) {
    ASSERT_TRUE (i);
    EXPECT_LE (i->min, lo * (1 - options.margin));
    EXPECT_GE (i->min, lo * (1 - options.margin) * (1 - 1e-3)); // rounded outward to 4 digits only
    EXPECT_GE (i->max, hi * (1 + options.margin));
    EXPECT_LE (i->max, hi * (1 + options.margin) * (1 + 1e-3));
  };
  check (learned.constraints.at ("body").volume, vmin[0], vmax[0]);
  check (learned.constraints.at ("arm").volume, vmin[1], vmax[1]);
  for (int l = 0; l < 3; ++l)
    check (learned.constraints.at ("body").size[l], amin[l], amax[l]);
  ASSERT_EQ (learned.constraints.at ("arm").distances.size (), 1u);
  check (learned.constraints.at ("arm").distances[0].distance, dmin, dmax);
  // Constraints the input does not have are not added (arm has no size constraint).
  EXPECT_FALSE (learned.constraints.at ("arm").size[0]);
  EXPECT_FALSE (learned.constraints.at ("body").shape[0]);
  // The learned model is a valid model file.
  sq::ObjectModel back;
  std::string error;
  EXPECT_TRUE (sq::parseObjectModel (sq::toJson (learned), back, error)) << error;
}

TEST (ModelLearning, UnseenPartsKeepTheInputModelsValues)
{
  const sq::ObjectModel model = toyModel ();
  sq::ModelLearning learning;
  learning.setInputModel (model);
  sq::ObjectModel learned;
  sq::LearningReport report;
  ASSERT_TRUE (learning.learn (toyExamples (model, 6, 0.1, 3), learned, report));
  const sq::PartConstraints &leg = learned.constraints.at ("leg");
  ASSERT_TRUE (leg.volume);
  EXPECT_EQ (leg.volume->min, 123);
  EXPECT_EQ (leg.volume->max, 4567);
  ASSERT_EQ (leg.distances.size (), 1u);
  EXPECT_EQ (leg.distances[0].distance.min, 11);
  EXPECT_EQ (leg.distances[0].distance.max, 22);
  const sq::LearnedQuantity *q = quantity (report, "leg", "volume");
  ASSERT_TRUE (q);
  EXPECT_FALSE (q->learned);
  EXPECT_EQ (q->observations, 0);
  EXPECT_NE (sq::toText (report).find ("leg volume: 0 observations, too few, kept the input's: [123, 4567]"),
             std::string::npos)
      << sq::toText (report);
  // Learned ones differ from the input's.
  EXPECT_TRUE (quantity (report, "body", "volume")->learned);
  EXPECT_NE (learned.constraints.at ("body").volume->min, 100);

  // Too few observations (min_observations) also keep the input's.
  sq::LearningOptions options;
  options.min_observations = 7;
  learning.setOptions (options);
  ASSERT_TRUE (learning.learn (toyExamples (model, 6, 0.1, 3), learned, report));
  EXPECT_EQ (learned.constraints.at ("body").volume->min, 100);
  EXPECT_EQ (learned.constraints.at ("body").volume->max, 100000);
}

TEST (ModelLearning, TrimDropsOutliers)
{
  const sq::ObjectModel model = toyModel ();
  sq::ModelLearning learning;
  learning.setInputModel (model);
  sq::LearningOptions options;
  options.learn_verification = false;
  options.margin = 0.0;
  options.max_centre_offset = 0.0; // hand-made points on a line
  options.outlier_factor = 0.0;
  learning.setOptions (options); // trim 0.05: one of 20 dropped per side
  std::vector<sq::LearningExample> examples;
  for (int i = 0; i < 20; ++i)
  {
    std::vector<std::pair<std::uint32_t, int>> points;
    add (points, 50, 1, 0);
    examples.push_back (handExample (points, {part (1, i == 7 ? 50.0 : 5.0 + 0.01 * i)}));
  }
  sq::ObjectModel learned;
  sq::LearningReport report;
  ASSERT_TRUE (learning.learn (examples, learned, report));
  const double v_outlier = part (1, 50.0).model.volume ();
  const double v_largest = part (1, 5.19).model.volume ();
  EXPECT_LT (learned.constraints.at ("body").volume->max, v_outlier / 100);
  EXPECT_LE (learned.constraints.at ("body").volume->max, v_largest * 1.001);
  // Without trimming the outlier sets the bound...
  options.trim = 0.0;
  learning.setOptions (options);
  ASSERT_TRUE (learning.learn (examples, learned, report));
  EXPECT_GE (learned.constraints.at ("body").volume->max, v_outlier);
  EXPECT_EQ (quantity (report, "body", "volume")->outliers, 0);
  // ... unless the far-outlier rule drops it (1000 times the others' volume), and only it.
  options.outlier_factor = 3.0;
  learning.setOptions (options);
  ASSERT_TRUE (learning.learn (examples, learned, report));
  EXPECT_EQ (quantity (report, "body", "volume")->outliers, 1);
  EXPECT_LE (learned.constraints.at ("body").volume->max, v_largest * 1.001);
  EXPECT_GE (learned.constraints.at ("body").volume->max, v_largest);
  EXPECT_LE (learned.constraints.at ("body").volume->min, part (1, 5.0).model.volume ());
}

TEST (ModelLearning, MinRealMatchesFromTheRecoveredCounts)
{
  const sq::ObjectModel model = toyModel ();
  sq::ModelLearning learning;
  learning.setInputModel (model);
  sq::LearningOptions options;
  options.learn_verification = false;
  options.max_centre_offset = 0.0; // the hand-made example's points lie on a line
  options.min_real_matches = 1;
  options.p_quantile = 0.0;
  learning.setOptions (options);
  std::vector<sq::LearningExample> examples = toyExamples (model, 4, 0.1, 5);
  std::vector<std::pair<std::uint32_t, int>> points;
  add (points, 50, 1, 0);
  examples.push_back (handExample (points, {part (1)})); // only the body
  sq::ObjectModel learned;
  sq::LearningReport report;
  ASSERT_TRUE (learning.learn (examples, learned, report));
  EXPECT_EQ (report.recovered_per_example, (std::vector<int> {2, 2, 2, 2, 1}));
  EXPECT_EQ (learned.verification.min_real_matches, 1); // the lowest count
  options.p_quantile = 0.5;
  learning.setOptions (options);
  ASSERT_TRUE (learning.learn (examples, learned, report));
  EXPECT_EQ (learned.verification.min_real_matches, 2);
  options.p_quantile = 0.0;
  options.min_real_matches = 3; // clamped to the number of parts at most... and at least this
  learning.setOptions (options);
  ASSERT_TRUE (learning.learn (examples, learned, report));
  EXPECT_EQ (learned.verification.min_real_matches, 3);
}

TEST (ModelLearning, MinConnectedMatchesCountsOnlyPartsJoinedToTheCentralPart)
{
  // A chain body - arm - hand and one body - leg - foot.
  const char *const chain = R"({
    "format": "pcl_superquadric.object_model", "version": 1, "name": "chain", "units": "mm",
    "parts": [{"name": "body", "a": [10, 8, 15], "e": [0.5, 0.5]}, {"name": "arm", "a": [4, 4, 12], "e": [0.3, 1.0]},
              {"name": "hand", "a": [3, 3, 4], "e": [0.5, 1.0]}, {"name": "leg", "a": [5, 5, 14], "e": [0.3, 1.0]},
              {"name": "foot", "a": [3, 3, 5], "e": [0.5, 1.0]}],
    "central_part": "body",
    "joints": [{"parent": "body", "child": "arm", "r_parent": [0, 0, 15], "r_child": [0, 0, -12], "type": "flexible"},
               {"parent": "arm", "child": "hand", "r_parent": [0, 0, 12], "r_child": [0, 0, -4], "type": "flexible"},
               {"parent": "body", "child": "leg", "r_parent": [0, 0, -15], "r_child": [0, 0, 14], "type": "flexible"},
               {"parent": "leg", "child": "foot", "r_parent": [0, 0, -14], "r_child": [0, 0, 5], "type": "flexible"}],
    "search_order": ["body", "arm", "hand", "leg", "foot"],
    "constraints": {"body": {"volume": [1, 100000]}, "arm": {"volume": [1, 100000]},
                    "hand": {"volume": [1, 100000]}, "leg": {"volume": [1, 100000]}, "foot": {"volume": [1, 100000]}},
    "verification": {"min_real_matches": 1}
  })";
  sq::ObjectModel model;
  std::string error;
  ASSERT_TRUE (sq::parseObjectModel (chain, model, error)) << error;
  sq::ModelLearning learning;
  learning.setInputModel (model);
  sq::LearningOptions options;
  options.learn_verification = false;
  options.max_centre_offset = 0.0; // the hand-made examples' points lie on a line
  options.min_real_matches = 1;
  options.p_quantile = 0.0;
  learning.setOptions (options);
  // Recovered labels 1..5 hold the points of model parts 0..4 (body, arm, hand, leg, foot).
  const auto example = [] (const std::vector<int> &recovered) {
    std::vector<std::pair<std::uint32_t, int>> points;
    std::vector<sq::SuperquadricPart> parts;
    for (const int p : recovered)
    {
      add (points, 40, static_cast<std::uint32_t> (p + 1), p);
      parts.push_back (part (static_cast<std::uint32_t> (p + 1)));
    }
    return handExample (points, parts);
  };
  const std::vector<sq::LearningExample> examples {
      example ({0, 1, 2, 3}), // all four, all joined
      example ({0, 2, 3}),    // the hand without its arm: 3 recovered, 2 joined (body, leg)
      example ({1, 2, 3}),    // no body: not counted for P_c
      example ({0, 1, 2})};   // 3 recovered, 3 joined
  sq::ObjectModel learned;
  sq::LearningReport report;
  ASSERT_TRUE (learning.learn (examples, learned, report));
  EXPECT_EQ (report.recovered_per_example, (std::vector<int> {4, 3, 3, 3}));
  EXPECT_EQ (report.connected_per_example, (std::vector<int> {4, 2, -1, 3}));
  EXPECT_EQ (learned.verification.min_real_matches, 3);
  EXPECT_EQ (learned.verification.min_connected_matches, 2); // the lowest joined count (P - 1 = 2 as well)
  EXPECT_EQ (report.min_connected_matches, 2);
  EXPECT_NE (sq::toText (report).find ("P_c = 2"), std::string::npos) << sq::toText (report);
  // The highest quantile: P = 4, and P_c the highest joined count, 4, capped at P - 1.
  options.p_quantile = 1.0;
  learning.setOptions (options);
  ASSERT_TRUE (learning.learn (examples, learned, report));
  EXPECT_EQ (learned.verification.min_real_matches, 4);
  EXPECT_EQ (learned.verification.min_connected_matches, 3);
  // The median: P = 3; the median joined count (3) capped at 2.
  options.p_quantile = 0.5;
  learning.setOptions (options);
  ASSERT_TRUE (learning.learn (examples, learned, report));
  EXPECT_EQ (learned.verification.min_real_matches, 3);
  EXPECT_EQ (learned.verification.min_connected_matches, 2);
  // Below the cap: the highest quantile over examples whose joined counts stay low (P = 4, P - 1 = 3, P_c = 2).
  options.p_quantile = 1.0;
  learning.setOptions (options);
  const std::vector<sq::LearningExample> loose {example ({1, 2, 3, 4}), example ({0, 2, 4}), example ({0, 3})};
  ASSERT_TRUE (learning.learn (loose, learned, report));
  EXPECT_EQ (report.connected_per_example, (std::vector<int> {-1, 1, 2}));
  EXPECT_EQ (learned.verification.min_real_matches, 4);
  EXPECT_EQ (learned.verification.min_connected_matches, 2);
  // P = 1 (an arm alone, the lowest quantile): P_c = 0, not checked.
  options.p_quantile = 0.0;
  learning.setOptions (options);
  std::vector<sq::LearningExample> more = examples;
  more.push_back (example ({1}));
  ASSERT_TRUE (learning.learn (more, learned, report));
  EXPECT_EQ (learned.verification.min_real_matches, 1);
  EXPECT_EQ (learned.verification.min_connected_matches, 0);
  // Off: 0, and the learned model is written without it.
  options.learn_min_connected = false;
  learning.setOptions (options);
  ASSERT_TRUE (learning.learn (examples, learned, report));
  EXPECT_EQ (learned.verification.min_connected_matches, 0);
  EXPECT_EQ (sq::toJson (learned).find ("min_connected_matches"), std::string::npos);
}

TEST (ModelLearning, TheInputsPcDoesNotFilterTheVerificationObservations)
{
  // E and D_i come from refits of the correct interpretations with P, P_c, E and D_i open: an input model whose P_c
  // exceeds what the examples show (body and arm joined: 2) changes nothing.
  const sq::ObjectModel model = toyModel ();
  sq::ObjectModel strict = model;
  strict.verification.min_connected_matches = 3;
  sq::LearningOptions options;
  options.min_real_matches = 2;
  const std::vector<sq::LearningExample> examples = toyExamples (model, 8, 0.08, 11);
  sq::ModelLearning learning;
  learning.setOptions (options);
  sq::ObjectModel plain_learned, strict_learned;
  sq::LearningReport plain_report, strict_report;
  learning.setInputModel (model);
  ASSERT_TRUE (learning.learn (examples, plain_learned, plain_report));
  learning.setInputModel (strict);
  ASSERT_TRUE (learning.learn (examples, strict_learned, strict_report));
  EXPECT_EQ (plain_report.verified_examples, 8);
  EXPECT_EQ (strict_report.verified_examples, 8);
  EXPECT_EQ (strict_learned.verification.max_fit_error, plain_learned.verification.max_fit_error);
  EXPECT_EQ (strict_learned.verification.max_pole_displacement, plain_learned.verification.max_pole_displacement);
  EXPECT_EQ (strict_learned.verification.min_connected_matches, 1); // learned: P = 2, so at most 1
}

TEST (ModelLearning, VerificationThresholdsAndTheLearnedModelRecognisesItsExamples)
{
  const sq::ObjectModel model = toyModel ();
  sq::ModelLearning learning;
  learning.setInputModel (model);
  sq::LearningOptions options;
  options.min_real_matches = 2;
  options.margin = 0.4;       // as data/models/figurine_segmented.json
  options.score_margin = 0.5; // the default, 1, writes none (below)
  options.open_joint_samples = 3; // likewise (the default, 0, writes none)
  learning.setOptions (options);
  const std::vector<sq::LearningExample> examples = toyExamples (model, 8, 0.08, 11);
  sq::ObjectModel learned;
  sq::LearningReport report;
  ASSERT_TRUE (learning.learn (examples, learned, report));
  EXPECT_EQ (report.verified_examples, 8);
  const sq::LearnedQuantity *d = quantity (report, "arm", "D");
  const sq::LearnedQuantity *e = quantity (report, "(reliable parts)", "E");
  ASSERT_TRUE (d && e);
  EXPECT_TRUE (d->learned);
  EXPECT_TRUE (e->learned);
  EXPECT_EQ (d->observations, 8);
  EXPECT_EQ (e->observations, 8); // the body (no D) gives E
  EXPECT_GE (learned.verification.max_pole_displacement.at ("arm"), d->observed_max * (1.0 + options.margin));
  EXPECT_GE (learned.verification.max_fit_error, e->observed_max * (1.0 + options.margin));
  EXPECT_EQ (learned.verification.score_margin, 0.5); // written with the limits
  EXPECT_EQ (learned.verification.open_joint_samples, 3);
  EXPECT_NE (sq::toJson (learned).find ("\"open_joint_samples\": 3"), std::string::npos);
  {
    sq::ModelLearning defaults;
    defaults.setInputModel (model);
    sq::LearningOptions d_options;
    d_options.min_real_matches = 2;
    defaults.setOptions (d_options);
    sq::ObjectModel plain;
    sq::LearningReport plain_report;
    ASSERT_TRUE (defaults.learn (examples, plain, plain_report));
    EXPECT_EQ (plain.verification.score_margin, 1.0); // none: the paper's verification
    EXPECT_EQ (sq::toJson (plain).find ("score_margin"), std::string::npos);
    EXPECT_EQ (plain.verification.open_joint_samples, 0);
    EXPECT_EQ (sq::toJson (plain).find ("open_joint_samples"), std::string::npos);
  }
  EXPECT_GT (learned.verification.max_fit_error, 0.0);
  EXPECT_LT (learned.verification.max_fit_error, 2.5); // exact surface points refit well: below the paper's E
  EXPECT_EQ (learned.verification.min_real_matches, 2);

  // The learned limits hold every training example: with the score threshold off, each is recognised with the
  // right matches. With the model's own score margin M (the examples show 2 of the 3 parts, P = 2), exactly those
  // whose correct interpretation scores at least P - M are: one more part would pay for the error, a bare P parts
  // must fit within half of the limits on average.
  int refused = 0;
  for (const sq::LearningExample &example : examples)
  {
    sq::InterpretationTreeRecognition recognition = withoutScoreThreshold (learned, example);
    std::vector<sq::RecognitionHypothesis> detections;
    ASSERT_TRUE (recognition.recognize (detections));
    ASSERT_EQ (detections.size (), 1u);
    ASSERT_TRUE (detections[0].matches[0].scene_label && detections[0].matches[1].scene_label);
    EXPECT_EQ (*detections[0].matches[0].scene_label, 1u);
    EXPECT_EQ (*detections[0].matches[1].scene_label, 2u);
    ASSERT_EQ (detections[0].real_matches, 2);
    const bool passes = detections[0].score >= 2 - learned.verification.score_margin;
    recognition.setVerificationOptions (sq::VerificationOptions ());
    std::vector<sq::RecognitionHypothesis> with_margin;
    ASSERT_TRUE (recognition.recognize (with_margin));
    EXPECT_EQ (with_margin.size (), passes ? 1u : 0u) << "score " << detections[0].score;
    refused += !passes;
  }
  EXPECT_LT (refused, static_cast<int> (examples.size ())); // most fit within half of the limits
}

TEST (ModelLearning, TheUpAxisIsLearnedFromTheSupportPlaneAndRefusesATiltedObject)
{
  // The toy examples stand on a table (yaw only): with a table plane part in each, the learned up axis is the body's
  // z, within a small angle; the learned model recognises every example and refuses one whose support is turned
  // by 90 degrees.
  const sq::ObjectModel model = toyModel ();
  std::vector<sq::LearningExample> examples = toyExamples (model, 8, 0.08, 11);
  sq::LearningOptions options;
  options.min_real_matches = 2;
  options.learn_up_axis = true;
  sq::ModelLearning learning;
  learning.setInputModel (model);
  learning.setOptions (options);
  sq::ObjectModel learned;
  sq::LearningReport report;
  // No plane in the examples: nothing observed, no up axis written.
  ASSERT_TRUE (learning.learn (examples, learned, report));
  EXPECT_EQ (report.up_observations, 0);
  EXPECT_FALSE (learned.verification.up_axis.has_value ());
  EXPECT_EQ (sq::toJson (learned).find ("up_axis"), std::string::npos);

  for (sq::LearningExample &example : examples)
  {
    sq::SuperquadricPart table;
    table.type = sq::PartModelType::PLANE;
    table.label = 99;
    table.support = 100000;
    // Stored facing down: findSupportPlane turns it to the objects' side.
    table.model = sq::Superquadric (Vector3d (300, 300, 0), 0, 0, Vector3d (0, 0, 0),
                                    Eigen::AngleAxisd (M_PI, Vector3d::UnitX ()).toRotationMatrix ());
    example.parts.push_back (table);
  }
  ASSERT_TRUE (learning.learn (examples, learned, report));
  EXPECT_EQ (report.up_observations, 8);
  ASSERT_TRUE (learned.verification.up_axis.has_value ());
  EXPECT_GT (learned.verification.up_axis->dot (Vector3d::UnitZ ()), std::cos (2.0 * M_PI / 180.0));
  EXPECT_TRUE (report.up_angle.learned);
  EXPECT_NEAR (learned.verification.max_up_angle * 180.0 / M_PI, report.up_angle.written.max, 1e-9);
  EXPECT_GE (report.up_angle.written.max, report.up_angle.observed_max * (1.0 + options.margin) - 1e-9);
  EXPECT_LT (report.up_angle.written.max, 10.0);
  EXPECT_NE (sq::toText (report).find ("up axis: 8 observations"), std::string::npos);
  // Written and read back.
  sq::ObjectModel back;
  std::string error;
  ASSERT_TRUE (sq::parseObjectModel (sq::toJson (learned), back, error)) << error;
  ASSERT_TRUE (back.verification.up_axis.has_value ());
  EXPECT_NEAR (back.verification.max_up_angle, learned.verification.max_up_angle, 1e-9);

  int found = 0, refused = 0;
  for (const sq::LearningExample &example : examples)
  {
    sq::InterpretationTreeRecognition recognition = withoutScoreThreshold (learned, example);
    std::vector<sq::RecognitionHypothesis> detections;
    ASSERT_TRUE (recognition.recognize (detections));
    found += detections.size () == 1u && detections[0].up_angle >= 0.0 &&
             detections[0].up_angle <= learned.verification.max_up_angle;
    recognition.setSupportNormal (Vector3d::UnitX ());
    ASSERT_TRUE (recognition.recognize (detections));
    refused += detections.empty ();
  }
  EXPECT_EQ (found, 8);
  EXPECT_EQ (refused, 8);

  // Examples in every orientation learn a limit that checks (almost) nothing.
  std::mt19937 rng (5);
  std::uniform_real_distribution<double> unit (-1.0, 1.0);
  std::vector<sq::LearningExample> tumbled = examples;
  for (sq::LearningExample &example : tumbled)
  {
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd (M_PI * unit (rng), Vector3d (unit (rng), unit (rng), unit (rng)).normalized ()).toRotationMatrix ();
    sq::SuperquadricPart &table = example.parts.back ();
    table.model.setRotation (r * table.model.getRotation ());
  }
  ASSERT_TRUE (learning.learn (tumbled, learned, report));
  EXPECT_EQ (report.up_observations, 8);
  EXPECT_GT (learned.verification.max_up_angle * 180.0 / M_PI, 60.0);
  EXPECT_LE (learned.verification.max_up_angle, M_PI);

  // Off (the default): the input's up axis is kept, nothing learned.
  options.learn_up_axis = false;
  learning.setOptions (options);
  sq::ObjectModel with_axis = model;
  with_axis.verification.up_axis = Vector3d::UnitY ();
  with_axis.verification.max_up_angle = 0.5;
  learning.setInputModel (with_axis);
  ASSERT_TRUE (learning.learn (examples, learned, report));
  EXPECT_EQ (report.up_observations, 0);
  ASSERT_TRUE (learned.verification.up_axis.has_value ());
  EXPECT_EQ (*learned.verification.up_axis, Vector3d::UnitY ());
  EXPECT_EQ (learned.verification.max_up_angle, 0.5);
}

TEST (ModelLearning, AllConstraintsAddsSizeShapeAndParentDistances)
{
  const sq::ObjectModel model = toyModel ();
  sq::ModelLearning learning;
  learning.setInputModel (model);
  sq::LearningOptions options;
  options.all_constraints = true;
  learning.setOptions (options);
  sq::ObjectModel learned;
  sq::LearningReport report;
  ASSERT_TRUE (learning.learn (toyExamples (model, 6, 0.1, 13), learned, report));
  const sq::PartConstraints &arm = learned.constraints.at ("arm");
  for (int l = 0; l < 3; ++l)
    EXPECT_TRUE (arm.size[l]);
  EXPECT_TRUE (arm.shape[0] && arm.shape[1]);
  // The leg: never seen, so nothing is added, its input constraints stay.
  EXPECT_FALSE (learned.constraints.at ("leg").size[0]);
  EXPECT_EQ (learned.constraints.at ("leg").volume->min, 123);
  sq::ObjectModel back;
  std::string error;
  EXPECT_TRUE (sq::parseObjectModel (sq::toJson (learned), back, error)) << error;
}

TEST (ModelLearning, DeterministicAndIndependentOfExampleOrder)
{
  const sq::ObjectModel model = toyModel ();
  sq::ModelLearning learning;
  learning.setInputModel (model);
  std::vector<sq::LearningExample> examples = toyExamples (model, 10, 0.1, 17);
  sq::ObjectModel a, b, c;
  sq::LearningReport ra, rb, rc;
  ASSERT_TRUE (learning.learn (examples, a, ra));
  ASSERT_TRUE (learning.learn (examples, b, rb));
  std::reverse (examples.begin (), examples.end ());
  ASSERT_TRUE (learning.learn (examples, c, rc));
  EXPECT_EQ (sq::toJson (a), sq::toJson (b));
  EXPECT_EQ (sq::toJson (a), sq::toJson (c));
  EXPECT_EQ (sq::toText (ra), sq::toText (rb));
}

TEST (ModelLearning, BadInput)
{
  const sq::ObjectModel model = toyModel ();
  sq::ModelLearning learning;
  learning.setInputModel (model);
  sq::ObjectModel learned = model;
  learned.name = "untouched";
  sq::LearningReport report;
  EXPECT_FALSE (learning.learn ({}, learned, report));
  std::vector<sq::LearningExample> examples = toyExamples (model, 2, 0.1, 19);
  sq::LearningExample no_cloud = examples[0];
  no_cloud.cloud.reset ();
  EXPECT_FALSE (learning.learn ({examples[0], no_cloud}, learned, report));
  sq::LearningExample short_truth = examples[0];
  short_truth.truth.pop_back ();
  EXPECT_FALSE (learning.learn ({short_truth}, learned, report));
  sq::LearningExample bad_truth = examples[0];
  bad_truth.truth[3] = 3; // the model has 3 parts: 0..2
  EXPECT_FALSE (learning.learn ({bad_truth}, learned, report));
  sq::LearningExample duplicate = examples[0];
  duplicate.parts[1].label = duplicate.parts[0].label;
  EXPECT_FALSE (learning.learn ({duplicate}, learned, report));
  std::vector<int> assignment;
  EXPECT_FALSE (learning.assign (duplicate, assignment));
  for (const auto &tweak : std::vector<std::function<void (sq::LearningOptions &)>> {
           [] (sq::LearningOptions &o) { o.margin = -0.1; }, [] (sq::LearningOptions &o) { o.margin = NAN; },
           [] (sq::LearningOptions &o) { o.min_overlap = 0.0; }, [] (sq::LearningOptions &o) { o.trim = 0.5; },
           [] (sq::LearningOptions &o) { o.p_quantile = 1.5; }, [] (sq::LearningOptions &o) { o.min_points = 0; },
           [] (sq::LearningOptions &o) { o.score_margin = -0.1; }, [] (sq::LearningOptions &o) { o.score_margin = 1.5; }, [] (sq::LearningOptions &o) { o.open_joint_samples = -1; },
           [] (sq::LearningOptions &o) { o.score_margin = NAN; }})
  {
    sq::LearningOptions o;
    tweak (o);
    learning.setOptions (o);
    EXPECT_FALSE (learning.learn (examples, learned, report));
  }
  EXPECT_EQ (learned.name, "untouched");
  sq::ModelLearning no_model;
  EXPECT_FALSE (no_model.learn (examples, learned, report));
}
