/*
 * Part-level recognition with interpretation trees (Krivic & Solina 2004): match constraints, the worked example
 * of Section 2.7 replayed on an H-object scene, the figurine in simulated scans, negatives, determinism.
 */
#include "test_paths.h"

#include <pcl/superquadric/common/euler_zyz.h>
#include <pcl/superquadric/recognition/interpretation_tree_recognition.h>
#include <pcl/superquadric/recognition/part_match_constraints.h>
#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/recognition/recognition_io.h>
#include <pcl/superquadric/io/superquadric_io.h>
#include <pcl/superquadric/recognition/support_plane.h>

#include <pcl/io/pcd_io.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <sstream>

namespace sq = pcl::superquadric;
using Eigen::Vector3d;
using sq::test::sourceDir;

namespace
{
sq::ObjectModel
loadModel (const std::string &name)
{
  sq::ObjectModel model;
  std::string error;
  EXPECT_TRUE (sq::loadObjectModel (sourceDir () + "/data/models/" + name, model, error)) << error;
  return model;
}

std::vector<sq::SuperquadricPart>
loadParts (const std::string &path)
{
  std::vector<sq::SuperquadricPart> parts;
  std::string error;
  EXPECT_TRUE (sq::loadSuperquadricPCD (path, parts, error)) << error;
  return parts;
}

sq::SuperquadricPart
part (std::uint32_t label, const Vector3d &a, double e1, double e2, const Vector3d &t,
      const Eigen::Matrix3d &r = Eigen::Matrix3d::Identity ())
{
  sq::SuperquadricPart p;
  p.label = label;
  p.model = sq::Superquadric (a, e1, e2, t, r);
  return p;
}

/** A plane part (a table): normal along local z of \a r, half extents 200 x 200, \a support points. */
sq::SuperquadricPart
planePart (std::uint32_t label, const Vector3d &t, const Eigen::Matrix3d &r, std::uint32_t support)
{
  sq::SuperquadricPart p;
  p.label = label;
  p.type = sq::PartModelType::PLANE;
  p.support = support;
  p.model = sq::Superquadric (Vector3d (200.0, 200.0, 0.0), 0.0, 0.0, t, r);
  return p;
}

/** The figurine's left/right counterpart of a part index (upper_arm_1 <-> upper_arm_2, ...): the model is
  * symmetric under a half turn of the torso, so swapping every pair is an equally valid interpretation. */
int
mirrorPart (const sq::ObjectModel &model, int index)
{
  std::string name = model.parts[index].name;
  if (name.size () > 2 && name[name.size () - 2] == '_')
  {
    name.back () = name.back () == '1' ? '2' : '1';
    return model.partIndex (name);
  }
  return index;
}

/** Real matches of a detection that name the right part of simulated object \a object (label 100 o + p + 1),
  * taking the mirror symmetry into account (the better of the direct and the mirrored reading). */
int
correctMatches (const sq::ObjectModel &model, const sq::RecognitionHypothesis &h, int object)
{
  int direct = 0, mirrored = 0;
  for (std::size_t i = 0; i < h.matches.size (); ++i)
  {
    if (!h.matches[i].scene_label)
      continue;
    const std::int64_t label = *h.matches[i].scene_label;
    direct += label == 100 * object + static_cast<std::int64_t> (i) + 1;
    mirrored += label == 100 * object + mirrorPart (model, static_cast<int> (i)) + 1;
  }
  return std::max (direct, mirrored);
}

int
objectOf (const sq::RecognitionHypothesis &h)
{
  std::map<int, int> votes;
  for (const auto &m : h.matches)
    if (m.scene_label)
      ++votes[static_cast<int> (*m.scene_label / 100)];
  int best = -1, count = 0;
  for (const auto &v : votes)
    if (v.second > count)
    {
      best = v.first;
      count = v.second;
    }
  return best;
}

std::string
labelsText (const std::vector<std::int64_t> &labels)
{
  std::ostringstream s;
  s << "(";
  for (std::size_t i = 0; i < labels.size (); ++i)
    s << (i ? "," : "") << (labels[i] < 0 ? std::string ("#") : std::to_string (labels[i]));
  s << ")";
  return s.str ();
}
} // namespace

// ---------------------------------------------------------------------------------------------------------------
// Match constraints (Section 2.5)

TEST (MatchConstraints, InertiaOrderingIsOrientationIndependent)
{
  // The head (8, 8, 10), e = (0.7, 1.0): lowest moment about z, so a' = (10, 8, 8) and e'_1 = e2.
  const sq::InertiaOrderedDescriptor head = sq::inertiaOrderedDescriptor (sq::Superquadric ({8, 8, 10}, 0.7, 1.0));
  EXPECT_EQ (head.axis[0], 2);
  EXPECT_DOUBLE_EQ (head.size[0], 10.0);
  EXPECT_DOUBLE_EQ (head.size[1], 8.0);
  EXPECT_DOUBLE_EQ (head.shape[0], 1.0);
  EXPECT_DOUBLE_EQ (head.shape[1], 0.7);
  // The same solid described with its long axis along x (a fitter may do that): a' and e' follow the axis.
  const sq::InertiaOrderedDescriptor bar = sq::inertiaOrderedDescriptor (sq::Superquadric ({20, 5, 4}, 0.1, 0.3));
  EXPECT_EQ (bar.axis[0], 0);
  EXPECT_DOUBLE_EQ (bar.size[0], 20.0);
  EXPECT_DOUBLE_EQ (bar.size[1], 5.0);
  EXPECT_DOUBLE_EQ (bar.size[2], 4.0);
  EXPECT_DOUBLE_EQ (bar.shape[0], 0.1); // lowest moment about x: e'_1 = e1
  EXPECT_DOUBLE_EQ (bar.shape[1], 0.3);
  // A pose does not change it.
  const sq::InertiaOrderedDescriptor turned = sq::inertiaOrderedDescriptor (
      sq::Superquadric ({20, 5, 4}, 0.1, 0.3, {1, 2, 3}, sq::rotationFromEulerZYZ (0.3, 1.1, -0.4)));
  EXPECT_EQ (turned.size, bar.size);
  EXPECT_EQ (turned.shape, bar.shape);
}

TEST (MatchConstraints, FigurineHeadAndTorsoConstraints)
{
  const sq::ObjectModel figurine = loadModel ("figurine.json");
  const sq::PartConstraints &head = figurine.constraints.at ("head");
  const auto features = [] (const sq::Superquadric &s) {
    sq::ScenePartFeatures f;
    f.descriptor = sq::inertiaOrderedDescriptor (s);
    f.volume = s.volume ();
    return f;
  };
  // The model head passes its own constraints.
  EXPECT_TRUE (sq::checkUnaryConstraints (head, features ({{8, 8, 10}, 0.7, 1.0}), 0.0, 0, false).ok ());
  // A box-like head fails on shape, with the reason.
  const sq::ConstraintCheck box = sq::checkUnaryConstraints (head, features ({{8, 8, 10}, 0.1, 0.1}), 0, 0, true);
  EXPECT_EQ (box.failure, sq::ConstraintFailure::SHAPE);
  EXPECT_NE (box.reason.find ("e'_1"), std::string::npos) << box.reason;
  // Too big a head: volume.
  EXPECT_EQ (sq::checkUnaryConstraints (head, features ({{12, 12, 14}, 0.7, 1.0}), 0, 0, false).failure,
             sq::ConstraintFailure::VOLUME);
  // Right volume, wrong proportions: a'_3 = 9.5 > 9 (size).
  EXPECT_EQ (sq::checkUnaryConstraints (head, features ({{9.5, 9.5, 9.6}, 0.7, 1.0}), 0, 0, false).failure,
             sq::ConstraintFailure::SIZE);

  // Torso: V' applies when other parts lie within S = 12 of the candidate, else V.
  const sq::PartConstraints &torso = figurine.constraints.at ("torso");
  const sq::Superquadric half_torso ({8, 6, 10}, 0.3, 0.9); // volume about 3000: below V_min = 3500
  ASSERT_LT (half_torso.volume (), 3500.0);
  ASSERT_GT (half_torso.volume (), 2750.0);
  std::vector<Vector3d> centres {{0, 0, 0}, {0, 0, 8}, {0, 0, 30}};
  std::vector<double> volumes {half_torso.volume (), half_torso.volume (), 99999.0};
  int neighbours = -1;
  const double sum = sq::extendedVolume (centres, volumes, 0, 12.0, {}, neighbours);
  EXPECT_EQ (neighbours, 1); // the part at 30 is too far
  EXPECT_DOUBLE_EQ (sum, 2.0 * half_torso.volume ());
  EXPECT_EQ (sq::checkUnaryConstraints (torso, features (half_torso), sum, 0, false).failure,
             sq::ConstraintFailure::VOLUME); // alone: plain volume, too small
  EXPECT_TRUE (sq::checkUnaryConstraints (torso, features (half_torso), sum, neighbours, false).ok ()); // V'
  EXPECT_EQ (sq::checkUnaryConstraints (torso, features (half_torso), 30000.0, 2, false).failure,
             sq::ConstraintFailure::EXTENDED_VOLUME);
  // The usable mask drops parts (e.g. planes).
  sq::extendedVolume (centres, volumes, 0, 12.0, {true, false, true}, neighbours);
  EXPECT_EQ (neighbours, 0);

  // Distance to the head: [16, 27].
  const sq::DistanceConstraint &d = torso.distances.at (0);
  EXPECT_TRUE (sq::checkDistanceConstraint (d, 20.0, false).ok ());
  EXPECT_EQ (sq::checkDistanceConstraint (d, 30.0, true).failure, sq::ConstraintFailure::DISTANCE);
  EXPECT_FALSE (sq::checkDistanceConstraint (d, 15.9, false).ok ());
}

TEST (MatchConstraints, AbsentConstraintsAreNotChecked)
{
  sq::PartConstraints none;
  sq::ScenePartFeatures f;
  f.volume = 1e9;
  f.descriptor.size = Vector3d (1e5, 1e-5, 3);
  EXPECT_TRUE (sq::checkUnaryConstraints (none, f, 0, 0, false).ok ());
  none.size[1] = sq::Interval {1, 2}; // only a'_2
  EXPECT_EQ (sq::checkUnaryConstraints (none, f, 0, 0, false).failure, sq::ConstraintFailure::SIZE);
}

// ---------------------------------------------------------------------------------------------------------------
// The worked example of Section 2.7 on an H-object scene (Figs. 5-7).
//
// h_object.json: A an upright cylinder (central), B a crossbar block joined rigidly to A with an 8 degree tilt,
// C an upright block joined rigidly to B; P = 2, rigid-angle tolerance 4 degrees. The scene has six parts,
// labelled 0-5 like Fig. 6A: 2 is A; 0 is a crossbar block on the other side of A, perpendicular to it (not
// tilted); 1 and 3 are upright blocks near 0; 4 and 5 are the true B and C. With the model's distance
// constraints a scene part cannot be B and C at once (the paper's labels (2, 0, 3) and (2, 3, 0) both being
// consistent needs that), so the true parts carry labels 4 and 5; the rejections come in the paper's order and
// for the paper's reasons: (2, 0, 1) because part 1 is too far from where the configured model puts C, (2, 0, 3)
// because the rigid joint A-B is perpendicular in the scene but tilted in the model, (2, 0, #) for the same
// joint, then the correct interpretation.

namespace
{
struct HScene
{
  sq::ObjectModel model;
  std::vector<sq::SuperquadricPart> parts;
};

HScene
makeHScene (bool with_true_c = true)
{
  HScene scene;
  scene.model = loadModel ("h_object.json");
  // The true object: neutral pose, A at the origin.
  const std::vector<sq::Superquadric> truth = sq::forwardKinematics (scene.model, Eigen::Isometry3d::Identity ());
  const sq::Superquadric &a = truth[scene.model.partIndex ("A")];
  const sq::Superquadric &b = truth[scene.model.partIndex ("B")];
  const sq::Superquadric &c = truth[scene.model.partIndex ("C")];
  const Vector3d ac = c.getTranslation () - a.getTranslation ();
  // 0: a crossbar on the far side of A, 26 from it, horizontal (perpendicular to A).
  scene.parts.push_back (part (0, {20, 5, 5}, 0.1, 0.1, {-26, 0, 0}));
  // 1: an upright block 27 from 0 and 46 from A (distances as for C), but 60 degrees off the line A-0.
  scene.parts.push_back (part (1, {5, 5, 30}, 0.1, 0.1, {-26 - 13.5, 23.4, 0}));
  scene.parts.push_back (part (2, a.getSize (), a.getEpsilon1 (), a.getEpsilon2 (), a.getTranslation (),
                               a.getRotation ()));
  // 3: an upright block where C would be if 0 were B.
  scene.parts.push_back (part (3, {5, 5, 30}, 0.1, 0.1, {-ac.x (), 0, ac.z ()}));
  scene.parts.push_back (part (4, b.getSize (), b.getEpsilon1 (), b.getEpsilon2 (), b.getTranslation (),
                               b.getRotation ()));
  if (with_true_c)
    scene.parts.push_back (part (5, c.getSize (), c.getEpsilon1 (), c.getEpsilon2 (), c.getTranslation (),
                                 c.getRotation ()));
  return scene;
}

struct Trace
{
  std::vector<sq::SearchTraceEntry> entries;
  std::vector<sq::SearchTraceEntry>
  leaves () const
  {
    std::vector<sq::SearchTraceEntry> out;
    for (const auto &e : entries)
      if (e.event == sq::SearchEvent::REJECTED || e.event == sq::SearchEvent::VERIFIED ||
          e.event == sq::SearchEvent::NOT_BETTER)
        out.push_back (e);
    return out;
  }
};

sq::SearchOptions
paperOptions ()
{
  // Scene order, as Fig. 7; verification at the leaves, as Algorithm 1; no object-size bound.
  const sq::SearchOptions options = sq::SearchOptions::paperAlgorithm ();
  EXPECT_FALSE (options.best_first);
  EXPECT_FALSE (options.interleave_verification);
  EXPECT_FALSE (options.bound_by_object_size);
  return options;
}

std::vector<sq::RecognitionHypothesis>
recognizeH (const HScene &scene, const sq::SearchOptions &options, Trace &trace, bool trace_inconsistent = false)
{
  sq::InterpretationTreeRecognition recognition;
  recognition.setObjectModels ({scene.model});
  recognition.setSceneParts (scene.parts);
  recognition.setSearchOptions (options);
  sq::VerificationOptions verification;
  verification.centre_tolerance_factor = 0.5; // the H-object is small: half a part's length
  recognition.setVerificationOptions (verification);
  recognition.setTraceCallback ([&trace] (const sq::SearchTraceEntry &e) { trace.entries.push_back (e); },
                                trace_inconsistent);
  std::vector<sq::RecognitionHypothesis> detections;
  EXPECT_TRUE (recognition.recognize (detections));
  return detections;
}
} // namespace

TEST (PaperExample, InterpretationsAreRejectedInThePapersOrder)
{
  const HScene scene = makeHScene ();
  Trace trace;
  const auto detections = recognizeH (scene, paperOptions (), trace, true);

  // The first nodes: A against 0 and 1 is inconsistent (shape: blocks, not a cylinder), A against 2 is
  // consistent and the search goes deeper.
  ASSERT_GE (trace.entries.size (), 3u);
  EXPECT_EQ (trace.entries[0].event, sq::SearchEvent::INCONSISTENT);
  EXPECT_EQ (labelsText (trace.entries[0].labels), "(0)");
  // (The crossbar's volume, 3955, is already below A's V_min = 4500.)
  EXPECT_NE (trace.entries[0].reason.find ("volume"), std::string::npos) << trace.entries[0].reason;
  EXPECT_EQ (trace.entries[1].event, sq::SearchEvent::INCONSISTENT);
  EXPECT_EQ (labelsText (trace.entries[1].labels), "(1)");
  EXPECT_NE (trace.entries[1].reason.find ("shape e'_1"), std::string::npos) << trace.entries[1].reason;
  EXPECT_EQ (trace.entries[2].labels.front (), 2); // next event is already below A = 2

  const auto leaves = trace.leaves ();
  std::string order;
  for (const auto &leaf : leaves)
    order += labelsText (leaf.labels) + ":" + sq::toString (leaf.stage) + " ";
  ASSERT_GE (leaves.size (), 4u) << order;
  EXPECT_EQ (labelsText (leaves[0].labels), "(2,0,1)") << order;
  EXPECT_EQ (leaves[0].event, sq::SearchEvent::REJECTED);
  EXPECT_EQ (leaves[0].stage, sq::VerificationStage::CONFIGURATION) << leaves[0].reason;
  EXPECT_NE (leaves[0].reason.find ("'C' (scene 1)"), std::string::npos) << leaves[0].reason;
  EXPECT_EQ (labelsText (leaves[1].labels), "(2,0,3)") << order;
  EXPECT_EQ (leaves[1].stage, sq::VerificationStage::RIGID_JOINT) << leaves[1].reason;
  EXPECT_NE (leaves[1].reason.find ("A-B"), std::string::npos) << leaves[1].reason;
  EXPECT_EQ (labelsText (leaves[2].labels), "(2,0,#)") << order;
  EXPECT_EQ (leaves[2].stage, sq::VerificationStage::RIGID_JOINT);
  EXPECT_EQ (labelsText (leaves[3].labels), "(2,4,5)") << order;
  EXPECT_EQ (leaves[3].event, sq::SearchEvent::VERIFIED);
  // Nothing after the correct one can beat it: (2, 4, #) and (2, #, x) are pruned by the bound.
  EXPECT_EQ (leaves.size (), 4u) << order;

  ASSERT_EQ (detections.size (), 1u);
  const sq::RecognitionHypothesis &h = detections[0];
  EXPECT_EQ (h.model_name, "h_object");
  EXPECT_EQ (h.real_matches, 3);
  ASSERT_EQ (h.matches.size (), 3u);
  EXPECT_EQ (*h.matches[0].scene_label, 2u);
  EXPECT_EQ (*h.matches[1].scene_label, 4u);
  EXPECT_EQ (*h.matches[2].scene_label, 5u);
  EXPECT_GT (h.score, 2.9); // exact parts: the refit hardly moves them
  EXPECT_LE (h.score, 3.0);
  // The pose is the true one (identity) and the refitted parts sit on the true parts.
  EXPECT_LT ((h.pose.block<3, 1> (0, 3)).norm (), 0.5);
  for (int i = 0; i < 3; ++i)
    EXPECT_LT ((h.parts[i].getTranslation () - scene.parts[i == 0 ? 2 : i + 3].model.getTranslation ()).norm (), 0.5);
}

TEST (PaperExample, WithTheTruePartCOccludedTheWildcardInterpretationWins)
{
  // "Let us imagine that part 0 is occluded ... (2, 3, #) is structurally sound": here the true C is missing.
  const HScene scene = makeHScene (false);
  Trace trace;
  const auto detections = recognizeH (scene, paperOptions (), trace, true);
  ASSERT_EQ (detections.size (), 1u);
  EXPECT_EQ (detections[0].real_matches, 2);
  EXPECT_EQ (*detections[0].matches[1].scene_label, 4u);
  EXPECT_FALSE (detections[0].matches[2].scene_label.has_value ());
  std::vector<std::string> verified;
  for (const auto &leaf : trace.leaves ())
    if (leaf.event == sq::SearchEvent::VERIFIED)
      verified.push_back (labelsText (leaf.labels));
  EXPECT_EQ (verified, (std::vector<std::string> {"(2,4,#)"}));
}

TEST (PaperExample, BestFirstFindsTheCorrectInterpretationFirst)
{
  const HScene scene = makeHScene ();
  Trace trace;
  sq::SearchOptions options; // defaults: best first, object-size bound, interleaved verification
  const auto detections = recognizeH (scene, options, trace);
  const auto leaves = trace.leaves ();
  ASSERT_FALSE (leaves.empty ());
  EXPECT_EQ (labelsText (leaves.front ().labels), "(2,4,5)");
  EXPECT_EQ (leaves.front ().event, sq::SearchEvent::VERIFIED);
  ASSERT_EQ (detections.size (), 1u);
  EXPECT_EQ (detections[0].real_matches, 3);
}

// ---------------------------------------------------------------------------------------------------------------
// The figurine

TEST (FigurineRecognition, IsolatedScanGroundTruthParts)
{
  const sq::ObjectModel figurine = loadModel ("figurine.json");
  sq::InterpretationTreeRecognition recognition;
  recognition.setObjectModels ({figurine});
  recognition.setSceneParts (loadParts (sourceDir () + "/data/scans/isolated_walking_view1.gt.pcd"));
  std::vector<sq::RecognitionHypothesis> detections;
  ASSERT_TRUE (recognition.recognize (detections));
  ASSERT_EQ (detections.size (), 1u);
  const sq::RecognitionHypothesis &h = detections[0];
  EXPECT_GE (h.real_matches, figurine.verification.min_real_matches);
  // Realistic parts: the shank_2 volume is 4081 > V_max = 4000, so at most 9 real matches.
  EXPECT_GE (correctMatches (figurine, h, 0), h.real_matches - 1);
  EXPECT_GE (correctMatches (figurine, h, 0), 8);
  EXPECT_EQ (h.parts.size (), figurine.parts.size ());
}

TEST (FigurineRecognition, ComplexSceneGroundTruthPartsTwoFigurines)
{
  const sq::ObjectModel figurine = loadModel ("figurine.json");
  sq::InterpretationTreeRecognition recognition;
  recognition.setObjectModels ({figurine});
  recognition.setSceneParts (loadParts (sourceDir () + "/data/scans/complex_scene02.gt.pcd"));
  std::vector<sq::RecognitionHypothesis> detections;
  ASSERT_TRUE (recognition.recognize (detections));
  ASSERT_EQ (detections.size (), 2u);
  std::set<int> objects;
  std::set<std::uint32_t> used;
  for (const auto &h : detections)
  {
    const int object = objectOf (h);
    objects.insert (object);
    EXPECT_GE (correctMatches (figurine, h, object), 9) << "object " << object;
    for (const auto &m : h.matches)
      if (m.scene_label)
        EXPECT_TRUE (used.insert (*m.scene_label).second) << "scene part " << *m.scene_label << " claimed twice";
  }
  EXPECT_EQ (objects, (std::set<int> {0, 1}));
  EXPECT_GE (detections[0].score, detections[1].score);
}

TEST (HObjectRecognition, SimpleScanGroundTruthPartsAndRangeImage)
{
  // data/scans/simple_h_object_view1: the H-object among blocks and cylinders (Fig. 5), ideal parts.
  const sq::ObjectModel h = loadModel ("h_object.json");
  const std::string base = sourceDir () + "/data/scans/simple_h_object_view1";
  pcl::PointCloud<pcl::PointXYZL>::Ptr scan (new pcl::PointCloud<pcl::PointXYZL>);
  ASSERT_EQ (pcl::io::loadPCDFile (base + ".pcd", *scan), 0);
  for (const bool with_scan : {false, true})
  {
    sq::InterpretationTreeRecognition recognition;
    recognition.setObjectModels ({h, loadModel ("figurine.json")});
    recognition.setSceneParts (loadParts (base + ".gt.pcd"));
    if (with_scan)
      recognition.setInputCloud (scan);
    std::vector<sq::RecognitionHypothesis> detections;
    ASSERT_TRUE (recognition.recognize (detections));
    ASSERT_EQ (detections.size (), 1u) << "with scan " << with_scan;
    EXPECT_EQ (detections[0].model_name, "h_object");
    EXPECT_EQ (detections[0].real_matches, 3);
    EXPECT_EQ (correctMatches (h, detections[0], 0), 3);
  }
}

TEST (FigurineRecognition, ClutterWithoutFigurineGivesNoDetection)
{
  // The complex scene's 31 other parts (boxes, cylinders, spheres, random superquadrics, H-objects) alone.
  const sq::ObjectModel figurine = loadModel ("figurine.json");
  std::vector<sq::SuperquadricPart> clutter;
  for (const auto &p : loadParts (sourceDir () + "/data/scans/complex_scene02.gt.pcd"))
    if (p.label > 200) // figurine parts are 1-10 and 101-110
      clutter.push_back (p);
  ASSERT_GE (clutter.size (), 20u);
  sq::InterpretationTreeRecognition recognition;
  recognition.setObjectModels ({figurine});
  recognition.setSceneParts (clutter);
  std::vector<sq::RecognitionHypothesis> detections;
  ASSERT_TRUE (recognition.recognize (detections));
  EXPECT_TRUE (detections.empty ()) << detections.size () << " detections, first score " << detections[0].score;
}

namespace
{
/** A simulated scan (ideal parts, no noise) of the figurine in a given pose among blocks on a table. */
sq::ScanResult
simulateFigurine (bool with_figurine, std::uint64_t seed)
{
  sq::SceneDescription scene;
  scene.units = "mm";
  scene.seed = seed;
  std::mt19937 rng (static_cast<std::uint32_t> (seed));
  std::uniform_real_distribution<double> u (-1.0, 1.0);
  if (with_figurine)
  {
    sq::SceneObject object;
    object.model = loadModel ("figurine.json");
    object.model_file = "figurine.json";
    object.model_path = sourceDir () + "/data/models/figurine.json";
    object.pose = Eigen::Translation3d (0, 0, 73.4) * Eigen::AngleAxisd (0.6 + 0.3 * u (rng), Vector3d::UnitZ ());
    const double d2r = M_PI / 180.0;
    object.joint_angles = {{"upper_arm_1", Vector3d (-90, 20, 0) * d2r}, {"upper_arm_2", Vector3d (90, 25, 0) * d2r},
                           {"forearm_1", Vector3d (90, 30, 0) * d2r},    {"thigh_1", Vector3d (90, 15, 0) * d2r},
                           {"thigh_2", Vector3d (-90, 10, 0) * d2r}};
    scene.objects.push_back (object);
  }
  for (int k = 0; k < 8; ++k)
  {
    const double angle = 2.0 * M_PI * k / 8.0 + 0.2 * u (rng);
    const Vector3d t (95.0 * std::cos (angle), 95.0 * std::sin (angle), 0.0);
    const Vector3d a (6 + 6 * std::abs (u (rng)), 6 + 6 * std::abs (u (rng)), 8 + 12 * std::abs (u (rng)));
    scene.superquadrics.emplace_back (a, k % 2 ? 0.1 : 0.6, k % 3 ? 1.0 : 0.3, Vector3d (t.x (), t.y (), a.z ()));
  }
  scene.planes.push_back ({Vector3d::Zero (), Vector3d::UnitZ ()});
  scene.sensor.position = Vector3d (0, -380, 420);
  scene.sensor.look_at = Vector3d (0, 0, 50);
  sq::ScanResult result;
  std::string error;
  EXPECT_TRUE (sq::renderScene (scene, result, error, 2)) << error;
  return result;
}

/** The correct interpretation of a simulated figurine scan: each scene part's labelled range points, and per model
  * part the scene part with its label when it has at least 50 points (figurine part p carries label p + 1). */
void
correctInterpretation (const sq::ObjectModel &figurine, const sq::ScanResult &scan,
                       std::vector<Eigen::Matrix3Xd> &regions, std::vector<int> &assignment)
{
  regions.assign (scan.parts.size (), Eigen::Matrix3Xd ());
  assignment.assign (figurine.parts.size (), -1);
  for (std::size_t s = 0; s < scan.parts.size (); ++s)
  {
    std::vector<Vector3d> points;
    for (const auto &p : scan.cloud)
      if (p.label == scan.parts[s].label && std::isfinite (p.z))
        points.emplace_back (p.x, p.y, p.z);
    regions[s].resize (3, static_cast<Eigen::Index> (points.size ()));
    for (std::size_t i = 0; i < points.size (); ++i)
      regions[s].col (static_cast<Eigen::Index> (i)) = points[i];
    const auto label = scan.parts[s].label;
    if (label >= 1 && label <= figurine.parts.size () && points.size () >= 50)
      assignment[label - 1] = static_cast<int> (s);
  }
}

/** Free-space reasoning over a simulated scan (its points and sensor origin). */
std::shared_ptr<sq::FreeSpaceCheck>
freeSpace (const pcl::PointCloud<pcl::PointXYZL> &cloud)
{
  auto check = std::make_shared<sq::FreeSpaceCheck> ();
  std::string error;
  EXPECT_TRUE (check->setObservation (cloud, error)) << error;
  return check;
}

/** A simulated figurine scan, a scan of the same place without it, and the figurine's correct interpretation. */
struct LookedThroughScene
{
  sq::ObjectModel figurine;
  sq::ScanResult scan, empty;
  std::vector<Eigen::Matrix3Xd> regions;
  std::vector<int> assignment;
};

LookedThroughScene
lookedThroughScene ()
{
  LookedThroughScene scene;
  scene.figurine = loadModel ("figurine.json");
  scene.scan = simulateFigurine (true, 7);
  scene.empty = simulateFigurine (false, 7);
  correctInterpretation (scene.figurine, scene.scan, scene.regions, scene.assignment);
  return scene;
}
} // namespace

TEST (FigurineRecognition, SimulatedScanWithRangeImageVerification)
{
  const sq::ObjectModel figurine = loadModel ("figurine.json");
  const sq::ScanResult scan = simulateFigurine (true, 7);
  ASSERT_GE (scan.parts.size (), 18u);
  sq::InterpretationTreeRecognition recognition;
  recognition.setObjectModels ({figurine});
  recognition.setSceneParts (scan.parts);
  recognition.setInputCloud (std::make_shared<pcl::PointCloud<pcl::PointXYZL>> (scan.cloud));
  std::vector<sq::RecognitionHypothesis> detections;
  ASSERT_TRUE (recognition.recognize (detections));
  ASSERT_EQ (detections.size (), 1u);
  const auto &h = detections[0];
  EXPECT_GE (h.real_matches, 8);
  EXPECT_EQ (correctMatches (figurine, h, 0), h.real_matches);
  // The refitted torso is where the simulator put it.
  EXPECT_LT ((h.pose.block<3, 1> (0, 3) - Vector3d (0, 0, 73.4)).norm (), 3.0);

  // Without the figurine: no detection.
  const sq::ScanResult negative = simulateFigurine (false, 7);
  recognition.setSceneParts (negative.parts);
  recognition.setInputCloud (std::make_shared<pcl::PointCloud<pcl::PointXYZL>> (negative.cloud));
  ASSERT_TRUE (recognition.recognize (detections));
  EXPECT_TRUE (detections.empty ());
}

TEST (FigurineRecognition, FreeSpaceRejectsPartsTheSensorLookedThrough)
{
  // The correct interpretation of a simulated scan, verified against the scan itself and against a scan of the
  // same place without the figurine (the sensor saw the table where the figurine's parts are claimed).
  const LookedThroughScene scene = lookedThroughScene ();
  const sq::ObjectModel &figurine = scene.figurine;
  const sq::ScanResult &scan = scene.scan, &empty = scene.empty;
  const std::vector<Eigen::Matrix3Xd> &regions = scene.regions;
  const std::vector<int> &assignment = scene.assignment;
  ASSERT_GE (std::count_if (assignment.begin (), assignment.end (), [] (int a) { return a >= 0; }), 8);
  sq::InterpretationVerifier verifier;
  verifier.setModel (figurine);
  verifier.setSceneParts (scan.parts);
  verifier.setRegions (regions);
  verifier.setOptions (sq::VerificationOptions ());
  verifier.setFreeSpaceCheck (freeSpace (scan.cloud));
  const sq::VerificationResult seen = verifier.verify (assignment);
  ASSERT_TRUE (seen.accepted ()) << seen.reason;
  for (std::size_t j = 0; j < assignment.size (); ++j)
    if (assignment[j] >= 0 && seen.part_free_space[j] >= 0.0)
      EXPECT_LE (seen.part_free_space[j], 0.1) << figurine.parts[j].name;

  verifier.setFreeSpaceCheck (freeSpace (empty.cloud));
  const sq::VerificationResult looked_through = verifier.verify (assignment);
  EXPECT_EQ (looked_through.stage, sq::VerificationStage::FREE_SPACE) << looked_through.reason;
  EXPECT_NE (looked_through.reason.find ("saw through"), std::string::npos) << looked_through.reason;

  // The checks off: accepted whatever the free space says; no check set: accepted too.
  sq::VerificationOptions off;
  off.max_free_space_fraction = 1.0;
  off.max_object_free_space_fraction = 1.0;
  off.max_unseen_free_space_fraction = 1.0; // (the correct interpretation's hidden forearm, seen through as well)
  verifier.setOptions (off);
  EXPECT_TRUE (verifier.verify (assignment).accepted ());
  verifier.setOptions (sq::VerificationOptions ());
  verifier.setFreeSpaceCheck (nullptr);
  EXPECT_TRUE (verifier.verify (assignment).accepted ());
}

TEST (FigurineRecognition, TheWholeObjectIsJudgedAgainstFreeSpaceAndByItsScore)
{
  // The object-level free-space check pools the samples of all judged parts; the score threshold is P - margin.
  const LookedThroughScene scene = lookedThroughScene ();
  const sq::ObjectModel &figurine = scene.figurine;
  const sq::ScanResult &scan = scene.scan, &empty = scene.empty;
  const std::vector<Eigen::Matrix3Xd> &regions = scene.regions;
  const std::vector<int> &assignment = scene.assignment;
  sq::VerificationOptions object_only; // the per-part and unseen-part checks off, the object check on
  object_only.max_free_space_fraction = 1.0;
  object_only.max_unseen_free_space_fraction = 1.0;
  object_only.max_object_free_space_fraction = 0.1;
  sq::InterpretationVerifier verifier;
  verifier.setModel (figurine);
  verifier.setSceneParts (scan.parts);
  verifier.setRegions (regions);
  verifier.setOptions (object_only);
  verifier.setFreeSpaceCheck (freeSpace (scan.cloud));
  const sq::VerificationResult seen = verifier.verify (assignment);
  ASSERT_TRUE (seen.accepted ()) << seen.reason;
  // The pooled fraction is a weighted mean of the parts' fractions.
  double lo = 1.0, hi = 0.0;
  for (const double f : seen.part_free_space)
    if (f >= 0.0)
    {
      lo = std::min (lo, f);
      hi = std::max (hi, f);
    }
  ASSERT_LE (lo, hi);
  EXPECT_GE (seen.free_space, lo - 1e-12);
  EXPECT_LE (seen.free_space, hi + 1e-12);
  EXPECT_LE (seen.free_space, 0.1);

  verifier.setFreeSpaceCheck (freeSpace (empty.cloud));
  const sq::VerificationResult looked_through = verifier.verify (assignment);
  EXPECT_EQ (looked_through.stage, sq::VerificationStage::FREE_SPACE) << looked_through.reason;
  EXPECT_NE (looked_through.reason.find ("the object"), std::string::npos) << looked_through.reason;
  sq::VerificationOptions off = object_only;
  off.max_object_free_space_fraction = 1.0;
  verifier.setOptions (off);
  const sq::VerificationResult unjudged = verifier.verify (assignment);
  EXPECT_TRUE (unjudged.accepted ()) << unjudged.reason;
  EXPECT_EQ (unjudged.free_space, -1.0); // neither check on: nothing is computed

  // Score: accepted at margin 1 with real matches R and score S < R; P = R and a margin just under R - S rejects it,
  // just over R - S accepts it.
  sq::ObjectModel strict = figurine;
  verifier.setFreeSpaceCheck (nullptr);
  sq::VerificationOptions no_score;
  no_score.score_margin = 1.0;
  verifier.setOptions (no_score);
  const sq::VerificationResult plain = verifier.verify (assignment);
  ASSERT_TRUE (plain.accepted ()) << plain.reason;
  const double gap = plain.real_matches - plain.score;
  ASSERT_GT (gap, 0.02);
  ASSERT_LT (gap, 0.98);
  strict.verification.min_real_matches = plain.real_matches;
  verifier.setModel (strict);
  sq::VerificationOptions margin = no_score;
  margin.score_margin = gap - 0.01;
  verifier.setOptions (margin);
  const sq::VerificationResult low = verifier.verify (assignment);
  EXPECT_EQ (low.stage, sq::VerificationStage::SCORE) << low.reason;
  EXPECT_STREQ (sq::toString (low.stage), "score");
  margin.score_margin = gap + 0.01;
  verifier.setOptions (margin);
  EXPECT_TRUE (verifier.verify (assignment).accepted ());

  // The model's own margin (verification.score_margin, as ModelLearning writes it) applies when the options leave
  // it unset, and an option set overrides it either way.
  strict.verification.score_margin = gap - 0.01;
  verifier.setModel (strict);
  verifier.setOptions (sq::VerificationOptions ());
  EXPECT_EQ (verifier.verify (assignment).stage, sq::VerificationStage::SCORE);
  verifier.setOptions (no_score);
  EXPECT_TRUE (verifier.verify (assignment).accepted ());
  strict.verification.score_margin = 1.0;
  verifier.setModel (strict);
  verifier.setOptions (sq::VerificationOptions ());
  EXPECT_TRUE (verifier.verify (assignment).accepted ());
  margin.score_margin = gap - 0.01;
  verifier.setOptions (margin);
  EXPECT_EQ (verifier.verify (assignment).stage, sq::VerificationStage::SCORE);
}

TEST (FigurineRecognition, MinConnectedMatchesIgnoresMatchesBelowAWildcard)
{
  // The correct interpretation with two limbs' upper parts made wildcards: the parts below them stay matched but
  // are joined to the torso through no matched joint.
  sq::ObjectModel figurine = loadModel ("figurine.json");
  const sq::ScanResult scan = simulateFigurine (true, 7);
  std::vector<Eigen::Matrix3Xd> regions;
  std::vector<int> assignment;
  correctInterpretation (figurine, scan, regions, assignment);
  ASSERT_GE (assignment[figurine.partIndex ("torso")], 0);
  const int all = static_cast<int> (std::count_if (assignment.begin (), assignment.end (), [] (int a) { return a >= 0; }));
  std::vector<int> cut = assignment;
  int limbs = 0;
  for (const auto &limb : std::vector<std::pair<std::string, std::string>> {
           {"upper_arm_1", "forearm_1"}, {"upper_arm_2", "forearm_2"}, {"thigh_1", "shank_1"}, {"thigh_2", "shank_2"}})
    if (limbs < 2 && assignment[figurine.partIndex (limb.first)] >= 0 && assignment[figurine.partIndex (limb.second)] >= 0)
    {
      cut[figurine.partIndex (limb.first)] = -1;
      ++limbs;
    }
  ASSERT_EQ (limbs, 2) << "the simulated view shows fewer than two whole limbs";
  sq::InterpretationVerifier verifier;
  verifier.setModel (figurine);
  verifier.setSceneParts (scan.parts);
  verifier.setRegions (regions);
  verifier.setOptions (sq::VerificationOptions ());
  EXPECT_EQ (verifier.connectedMatches (assignment), all);
  EXPECT_EQ (verifier.connectedMatches (cut), all - 4); // two wildcards, two matches below them
  std::vector<int> no_torso = assignment;
  no_torso[figurine.partIndex ("torso")] = -1;
  EXPECT_EQ (verifier.connectedMatches (no_torso), 0); // the central part a wildcard
  ASSERT_TRUE (verifier.verify (cut).accepted ()) << verifier.verify (cut).reason; // Table 4: no P_c

  // P = P_c = the joined count: accepted; one more: rejected at the size stage, although P alone would pass.
  figurine.verification.min_real_matches = all - 4;
  figurine.verification.min_connected_matches = all - 4;
  verifier.setModel (figurine);
  EXPECT_TRUE (verifier.verify (cut).accepted ());
  figurine.verification.min_connected_matches = all - 3;
  figurine.verification.min_real_matches = all - 3;
  verifier.setModel (figurine);
  const sq::VerificationResult rejected = verifier.verify (cut);
  EXPECT_EQ (rejected.real_matches, all - 2);
  EXPECT_EQ (rejected.stage, sq::VerificationStage::SIZE);
  EXPECT_NE (rejected.reason.find ("P_c"), std::string::npos) << rejected.reason;
  EXPECT_TRUE (verifier.verify (assignment).accepted ()) << verifier.verify (assignment).reason;
}

// A wildcard hanging from a matched part is hidden or missing from the view, so somewhere it could hang lies out of
// sight; where the sensor saw through every such place, the interpretation is not a view of the object.
TEST (FigurineRecognition, AWildcardSeenThroughWhereverItCouldHangRejectsTheInterpretation)
{
  const LookedThroughScene scene = lookedThroughScene ();
  const sq::ObjectModel &figurine = scene.figurine;
  const int head = figurine.partIndex ("head");
  std::vector<int> assignment = scene.assignment;
  ASSERT_GE (assignment[head], 0);
  const std::uint32_t head_label = scene.scan.parts[static_cast<std::size_t> (assignment[head])].label;
  assignment[head] = -1; // the head a wildcard
  // The scan with the head's pixels as the sensor saw them without the figurine (what lies behind the head), and
  // with them 40 mm nearer the sensor (something in front of the head).
  const pcl::PointCloud<pcl::PointXYZL> &cloud = scene.scan.cloud;
  ASSERT_EQ (cloud.size (), scene.empty.cloud.size ());
  pcl::PointCloud<pcl::PointXYZL> headless = cloud, hidden = cloud;
  const Eigen::Vector3f origin = cloud.sensor_origin_.head<3> ();
  std::size_t head_pixels = 0, seen_behind = 0;
  for (std::size_t i = 0; i < cloud.size (); ++i)
    if (cloud[i].label == head_label && std::isfinite (cloud[i].z))
    {
      ++head_pixels;
      headless[i] = scene.empty.cloud[i];
      seen_behind += std::isfinite (headless[i].z);
      const Eigen::Vector3f p = cloud[i].getVector3fMap ();
      hidden[i].getVector3fMap () = p + 40.0f * (origin - p).normalized ();
    }
  ASSERT_GE (head_pixels, 100u);
  ASSERT_GE (seen_behind, head_pixels * 9 / 10); // the sensor saw the table behind the head
  sq::VerificationOptions on, off;
  ASSERT_EQ (on.max_unseen_free_space_fraction, 0.3); // the default
  off.max_unseen_free_space_fraction = 1.0;
  sq::InterpretationVerifier verifier;
  verifier.setModel (figurine);
  verifier.setSceneParts (scene.scan.parts);
  verifier.setRegions (scene.regions);
  verifier.setOptions (on);

  // The head there but unmatched (its segment given to no part, or to another): its own pose is explained.
  verifier.setFreeSpaceCheck (freeSpace (cloud));
  const sq::VerificationResult present = verifier.verify (assignment);
  EXPECT_TRUE (present.accepted ()) << present.reason;
  // The head hidden behind something: accepted.
  verifier.setFreeSpaceCheck (freeSpace (hidden));
  const sq::VerificationResult occluded = verifier.verify (assignment);
  EXPECT_TRUE (occluded.accepted ()) << occluded.reason;
  // The sensor saw the table where the head would be: no head can hang from that torso unseen.
  verifier.setFreeSpaceCheck (freeSpace (headless));
  const sq::VerificationResult missing = verifier.verify (assignment);
  EXPECT_EQ (missing.stage, sq::VerificationStage::FREE_SPACE) << missing.reason;
  EXPECT_NE (missing.reason.find ("wildcard 'head'"), std::string::npos) << missing.reason;
  EXPECT_NE (missing.reason.find ("'torso'"), std::string::npos) << missing.reason;
  // Matched, the head itself is what the sensor looked through (the part's own free-space check).
  const sq::VerificationResult claimed = verifier.verify (scene.assignment);
  EXPECT_EQ (claimed.stage, sq::VerificationStage::FREE_SPACE) << claimed.reason;
  EXPECT_NE (claimed.reason.find ("part 'head'"), std::string::npos) << claimed.reason;
  // The check off: accepted.
  verifier.setOptions (off);
  const sq::VerificationResult unchecked = verifier.verify (assignment);
  EXPECT_TRUE (unchecked.accepted ()) << unchecked.reason;
}

// The parts of one object touch at their joints, or the gap between them is hidden; a gap the sensor looked
// through opens the joint, and a child across it does not count towards P_c.
TEST (FigurineRecognition, AJointTheSensorSawThroughIsOpenAndDoesNotCountTowardsPc)
{
  LookedThroughScene scene = lookedThroughScene ();
  sq::ObjectModel &figurine = scene.figurine;
  const std::vector<int> &assignment = scene.assignment;
  const int head = figurine.partIndex ("head"), torso = figurine.partIndex ("torso");
  ASSERT_GE (assignment[head], 0);
  ASSERT_GE (assignment[torso], 0);
  int head_joint = -1;
  for (std::size_t k = 0; k < figurine.joints.size (); ++k)
    if (figurine.joints[k].child == "head")
      head_joint = static_cast<int> (k);
  ASSERT_GE (head_joint, 0);
  const int all = static_cast<int> (std::count_if (assignment.begin (), assignment.end (), [] (int a) { return a >= 0; }));
  figurine.verification.min_real_matches = all;
  figurine.verification.min_connected_matches = all;
  figurine.verification.open_joint_samples = 3; // the model's, used while the options leave it unset

  // The head's region lifted 20 mm off the torso (its superquadric left where it is): a 20 mm gap above the torso.
  std::vector<Eigen::Matrix3Xd> lifted = scene.regions;
  lifted[static_cast<std::size_t> (assignment[head])].row (2).array () += 20.0;
  sq::InterpretationVerifier verifier;
  verifier.setModel (figurine);
  verifier.setSceneParts (scene.scan.parts);
  verifier.setOptions (sq::VerificationOptions ());
  int open_joint = -2;

  // The true interpretation in its own scan: every joint's regions touch, or their gap is hidden.
  verifier.setRegions (scene.regions);
  verifier.setFreeSpaceCheck (freeSpace (scene.scan.cloud));
  EXPECT_EQ (verifier.closedConnectedMatches (assignment, open_joint), all);
  EXPECT_EQ (open_joint, -1);
  EXPECT_TRUE (verifier.verify (assignment).accepted ()) << verifier.verify (assignment).reason;
  // The head's region touches the torso's: not judged even where the sensor saw the table behind both.
  verifier.setFreeSpaceCheck (freeSpace (scene.empty.cloud));
  EXPECT_FALSE (verifier.jointSeenOpen (head_joint, assignment));

  // The gap hidden: in the scan with the figurine, the sensor saw the real head in front of the bridge.
  verifier.setRegions (lifted);
  verifier.setFreeSpaceCheck (freeSpace (scene.scan.cloud));
  EXPECT_FALSE (verifier.jointSeenOpen (head_joint, assignment));
  EXPECT_EQ (verifier.closedConnectedMatches (assignment, open_joint), all);
  // (the lifted head itself lies where the sensor saw through: the part's free-space check rejects it)
  EXPECT_EQ (verifier.verify (assignment).stage, sq::VerificationStage::FREE_SPACE) << verifier.verify (assignment).reason;

  // The gap seen through: in the scan without the figurine, the sensor saw the table behind the bridge.
  verifier.setFreeSpaceCheck (freeSpace (scene.empty.cloud));
  EXPECT_TRUE (verifier.jointSeenOpen (head_joint, assignment));
  EXPECT_EQ (verifier.connectedMatches (assignment), all); // matched joints, open or not
  const int closed = verifier.closedConnectedMatches (assignment, open_joint);
  EXPECT_LE (closed, all - 1);
  EXPECT_GE (open_joint, 0);
  const sq::VerificationResult rejected = verifier.verify (assignment);
  EXPECT_EQ (rejected.stage, sq::VerificationStage::SIZE);
  EXPECT_NE (rejected.reason.find ("saw through the gap between"), std::string::npos) << rejected.reason;
  EXPECT_NE (rejected.reason.find (std::to_string (closed) + " matches"), std::string::npos) << rejected.reason;

  // The check off (the options override the model's), or a model without P_c: not judged.
  sq::VerificationOptions off;
  off.open_joint_samples = 0;
  off.max_free_space_fraction = off.max_object_free_space_fraction = 1.0; // (the lifted region is refitted too)
  verifier.setOptions (off);
  EXPECT_FALSE (verifier.jointSeenOpen (head_joint, assignment));
  EXPECT_EQ (verifier.closedConnectedMatches (assignment, open_joint), all);
  EXPECT_NE (verifier.verify (assignment).stage, sq::VerificationStage::SIZE) << verifier.verify (assignment).reason;
  sq::VerificationOptions on = off;
  on.open_joint_samples = 3;
  verifier.setOptions (on);
  EXPECT_EQ (verifier.verify (assignment).stage, sq::VerificationStage::SIZE);
  figurine.verification.min_connected_matches = all;
  figurine.verification.open_joint_samples = 0; // a model without the check, the options unset: off
  verifier.setModel (figurine);
  verifier.setOptions (sq::VerificationOptions ());
  EXPECT_FALSE (verifier.jointSeenOpen (head_joint, assignment));
  on.open_joint_samples = 3; // the options switch it on for such a model
  verifier.setOptions (on);
  EXPECT_TRUE (verifier.jointSeenOpen (head_joint, assignment));
  figurine.verification.min_connected_matches = 0;
  verifier.setModel (figurine);
  EXPECT_NE (verifier.verify (assignment).stage, sq::VerificationStage::SIZE) << verifier.verify (assignment).reason;
}

// ---------------------------------------------------------------------------------------------------------------
// The support plane and the model's up axis (beyond the paper)

TEST (SupportPlane, TheLargestPlaneIsTheSupportAndItsNormalPointsToTheObjects)
{
  const Eigen::Matrix3d down = Eigen::AngleAxisd (M_PI, Vector3d::UnitX ()).toRotationMatrix (); // normal -z
  std::vector<sq::SuperquadricPart> parts;
  parts.push_back (part (1, {5, 5, 10}, 0.5, 0.5, {0, 0, 60}));
  parts.back ().support = 800;
  parts.push_back (planePart (2, {0, 0, 40}, Eigen::AngleAxisd (M_PI / 2, Vector3d::UnitY ()).toRotationMatrix (), 300));
  parts.push_back (planePart (3, {0, 0, 0}, down, 9000)); // the table, its stored normal facing down
  sq::SupportPlane plane;
  ASSERT_TRUE (sq::findSupportPlane (parts, plane));
  EXPECT_EQ (plane.label, 3u);
  EXPECT_EQ (plane.support, 9000u);
  EXPECT_GT (plane.normal.dot (Vector3d::UnitZ ()), 1.0 - 1e-9); // turned up, to the object's side
  // The object below the plane (a ceiling seen from below): the normal points down.
  parts[0].model.setTranslation (Vector3d (0, 0, -60));
  ASSERT_TRUE (sq::findSupportPlane (parts, plane));
  EXPECT_LT (plane.normal.dot (Vector3d::UnitZ ()), -1.0 + 1e-9);
  // Parts without points (built in code) still say which side is up.
  for (auto &p : parts)
    if (p.type == sq::PartModelType::SUPERQUADRIC)
      p.support = 0;
  parts[0].model.setTranslation (Vector3d (0, 0, 60));
  ASSERT_TRUE (sq::findSupportPlane (parts, plane));
  EXPECT_GT (plane.normal.z (), 0.99);
}

TEST (SupportPlane, NoSupportWithoutALargeEnoughPlaneOrAnObjectOrWithBadOptions)
{
  sq::SupportPlane plane;
  std::vector<sq::SuperquadricPart> parts;
  EXPECT_FALSE (sq::findSupportPlane (parts, plane)); // empty scene
  parts.push_back (part (1, {5, 5, 10}, 0.5, 0.5, {0, 0, 60}));
  parts.back ().support = 5000;
  EXPECT_FALSE (sq::findSupportPlane (parts, plane)); // no plane
  parts.push_back (planePart (2, {0, 0, 0}, Eigen::Matrix3d::Identity (), 1000));
  EXPECT_FALSE (sq::findSupportPlane (parts, plane)); // 1000 of 6000 points: a strip, not a table (< 0.2)
  EXPECT_TRUE (sq::findSupportPlane (parts, plane, 0.1));
  for (const double bad : {0.0, -0.5, 1.5, std::numeric_limits<double>::quiet_NaN ()})
    EXPECT_FALSE (sq::findSupportPlane (parts, plane, bad)) << bad;
  // Only the plane: nothing says which side is up.
  EXPECT_FALSE (sq::findSupportPlane ({parts[1]}, plane));
  // An object in the plane itself: neither side.
  parts[0].model.setTranslation (Vector3d (10, 0, 0));
  EXPECT_FALSE (sq::findSupportPlane (parts, plane, 0.1));
  // A plane whose pose is not finite is no support.
  parts[0].model.setTranslation (Vector3d (0, 0, 60));
  parts[1].model.setTranslation (Vector3d (std::numeric_limits<double>::quiet_NaN (), 0, 0));
  EXPECT_FALSE (sq::findSupportPlane (parts, plane, 0.1));
}

TEST (FigurineRecognition, TheUpAxisRefusesAFigurineTheSupportPlaneSaysIsUpsideDown)
{
  // The bundled isolated scan's ground-truth parts stand on the table (world z up); the table is added as the
  // scene's largest plane part.
  sq::ObjectModel figurine = loadModel ("figurine.json");
  std::vector<sq::SuperquadricPart> parts = loadParts (sourceDir () + "/data/scans/isolated_walking_view1.gt.pcd");
  std::vector<sq::RecognitionHypothesis> detections;
  sq::InterpretationTreeRecognition recognition;
  recognition.setObjectModels ({figurine});
  recognition.setSceneParts (parts);
  ASSERT_TRUE (recognition.recognize (detections));
  ASSERT_EQ (detections.size (), 1u);
  EXPECT_EQ (detections[0].up_angle, -1.0); // the model has no up axis: not measured
  const double score = detections[0].score;
  const int correct = correctMatches (figurine, detections[0], 0);

  figurine.verification.up_axis = Vector3d::UnitZ ();
  figurine.verification.max_up_angle = 30.0 * M_PI / 180.0;
  recognition.setObjectModels ({figurine});
  // No plane in the scene: nothing to check against (a warning), the same detection.
  ASSERT_TRUE (recognition.recognize (detections));
  ASSERT_EQ (detections.size (), 1u);
  Vector3d normal;
  EXPECT_FALSE (recognition.foundSupport (normal));
  EXPECT_EQ (detections[0].up_angle, -1.0);

  parts.push_back (planePart (900, {0, 0, 0}, Eigen::Matrix3d::Identity (), 200000));
  recognition.setSceneParts (parts);
  ASSERT_TRUE (recognition.recognize (detections));
  ASSERT_TRUE (recognition.foundSupport (normal));
  EXPECT_GT (normal.z (), 0.999);
  ASSERT_EQ (detections.size (), 1u);
  EXPECT_EQ (correctMatches (figurine, detections[0], 0), correct);
  EXPECT_DOUBLE_EQ (detections[0].score, score);
  EXPECT_GE (detections[0].up_angle, 0.0);
  EXPECT_LT (detections[0].up_angle, 10.0 * M_PI / 180.0); // standing upright

  // The same parts with the support below them turned over (as if the figurine hung upside down from it): every
  // interpretation with the figurine's own parts is refused at the support stage.
  int refused = 0;
  recognition.setTraceCallback ([&refused] (const sq::SearchTraceEntry &e) {
    refused += e.event == sq::SearchEvent::REJECTED && e.stage == sq::VerificationStage::SUPPORT;
  });
  recognition.setSupportNormal (-Vector3d::UnitZ ());
  ASSERT_TRUE (recognition.recognize (detections));
  EXPECT_GT (refused, 0);
  for (const auto &h : detections)
  {
    EXPECT_LE (h.up_angle, figurine.verification.max_up_angle);
    EXPECT_LT (correctMatches (figurine, h, 0), figurine.verification.min_real_matches);
  }
  // The option overrides the model's limit: 180 degrees checks nothing.
  sq::VerificationOptions off;
  off.max_up_angle = M_PI;
  recognition.setVerificationOptions (off);
  ASSERT_TRUE (recognition.recognize (detections));
  ASSERT_EQ (detections.size (), 1u);
  EXPECT_EQ (correctMatches (figurine, detections[0], 0), correct);
  EXPECT_GT (detections[0].up_angle, 170.0 * M_PI / 180.0);
  // A normal that is not finite clears it (the scene's plane again); out-of-range limits are refused.
  recognition.setSupportNormal (Vector3d (std::numeric_limits<double>::quiet_NaN (), 0, 1));
  EXPECT_FALSE (recognition.getSupportNormal ().has_value ());
  for (const double bad : {-0.1, M_PI + 0.1, std::numeric_limits<double>::quiet_NaN ()})
  {
    sq::VerificationOptions options;
    options.max_up_angle = bad;
    recognition.setVerificationOptions (options);
    EXPECT_FALSE (recognition.recognize (detections)) << bad;
  }
}

TEST (FigurineRecognition, Deterministic)
{
  const sq::ObjectModel figurine = loadModel ("figurine.json");
  const auto parts = loadParts (sourceDir () + "/data/scans/complex_scene02.gt.pcd");
  std::string first;
  for (int run = 0; run < 2; ++run)
  {
    sq::InterpretationTreeRecognition recognition;
    recognition.setObjectModels ({figurine, loadModel ("h_object.json")});
    recognition.setSceneParts (parts);
    std::vector<sq::RecognitionHypothesis> detections;
    ASSERT_TRUE (recognition.recognize (detections));
    const std::string json = sq::detectionsToJson (detections);
    if (run == 0)
      first = json;
    else
      EXPECT_EQ (json, first);
  }
  EXPECT_NE (first.find ("\"figurine\""), std::string::npos);
}

TEST (FigurineRecognition, BadInput)
{
  const sq::ObjectModel figurine = loadModel ("figurine.json");
  sq::InterpretationTreeRecognition recognition;
  std::vector<sq::RecognitionHypothesis> detections;
  // No model.
  EXPECT_FALSE (recognition.recognize (detections));
  // A model built in code that references an unknown part, or has a joint cycle: rejected, no crash.
  sq::ObjectModel broken = figurine;
  broken.search_order[0] = "hand";
  recognition.setObjectModels ({broken});
  EXPECT_FALSE (recognition.recognize (detections));
  broken = figurine;
  broken.joints[0].parent = "neck";
  recognition.setObjectModels ({figurine, broken});
  EXPECT_FALSE (recognition.recognize (detections));
  recognition.setObjectModels ({figurine});
  // Empty scene: nothing, no error.
  EXPECT_TRUE (recognition.recognize (detections));
  EXPECT_TRUE (detections.empty ());
  // Duplicate labels: error.
  auto parts = loadParts (sourceDir () + "/data/scans/isolated_walking_view1.gt.pcd");
  auto duplicated = parts;
  duplicated.push_back (parts[0]);
  recognition.setSceneParts (duplicated);
  EXPECT_FALSE (recognition.recognize (detections));
  // A NaN part is skipped, the rest still recognised.
  auto with_nan = parts;
  with_nan.push_back (part (999, {std::numeric_limits<double>::quiet_NaN (), 1, 1}, 1, 1, {0, 0, 0}));
  recognition.setSceneParts (with_nan);
  EXPECT_TRUE (recognition.recognize (detections));
  EXPECT_EQ (detections.size (), 1u);
  // A labelled cloud whose labels match no part: verification has no points, nothing is accepted, no crash.
  pcl::PointCloud<pcl::PointXYZL>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZL>);
  for (int i = 0; i < 100; ++i)
  {
    pcl::PointXYZL p;
    p.x = p.y = p.z = static_cast<float> (i);
    p.label = 5000;
    cloud->push_back (p);
  }
  recognition.setSceneParts (parts);
  recognition.setInputCloud (cloud);
  EXPECT_TRUE (recognition.recognize (detections));
  EXPECT_TRUE (detections.empty ());
  // Absurd free-space options: an error, not a silent default.
  for (double bad : {-0.1, std::numeric_limits<double>::quiet_NaN ()})
  {
    sq::VerificationOptions options;
    options.max_free_space_fraction = bad;
    recognition.setVerificationOptions (options);
    EXPECT_FALSE (recognition.recognize (detections)) << bad;
    options = sq::VerificationOptions ();
    options.free_space_margin_factor = bad;
    recognition.setVerificationOptions (options);
    EXPECT_FALSE (recognition.recognize (detections)) << bad;
    options = sq::VerificationOptions ();
    options.max_object_free_space_fraction = bad;
    recognition.setVerificationOptions (options);
    EXPECT_FALSE (recognition.recognize (detections)) << bad;
    options = sq::VerificationOptions ();
    options.max_unseen_free_space_fraction = bad;
    recognition.setVerificationOptions (options);
    EXPECT_FALSE (recognition.recognize (detections)) << bad;
  }
  for (double bad : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN ()})
  {
    sq::VerificationOptions options;
    options.score_margin = bad;
    recognition.setVerificationOptions (options);
    EXPECT_FALSE (recognition.recognize (detections)) << bad;
  }
  {
    sq::VerificationOptions options;
    options.open_joint_samples = -1;
    recognition.setVerificationOptions (options);
    EXPECT_FALSE (recognition.recognize (detections));
  }
  recognition.setVerificationOptions (sq::VerificationOptions ());
  EXPECT_TRUE (recognition.recognize (detections));
}

TEST (RecognitionIO, DetectionsJson)
{
  const HScene scene = makeHScene ();
  Trace trace;
  const auto detections = recognizeH (scene, sq::SearchOptions (), trace);
  const std::string json = sq::detectionsToJson (detections);
  for (const char *key : {"\"detections\"", "\"model\": \"h_object\"", "\"score\"", "\"matches\"", "\"model_part\"",
                          "\"scene_part\": 4", "\"pose\"", "\"parts\"", "\"euler_zyz\"", "\"a\"", "\"e\"", "\"t\""})
    EXPECT_NE (json.find (key), std::string::npos) << key << "\n" << json;
  const std::string empty = sq::detectionsToJson ({});
  EXPECT_NE (empty.find ("\"detections\": []"), std::string::npos) << empty;
}
