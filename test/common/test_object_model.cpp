/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * Object models (JSON) and forward kinematics: the paper's figurine (Krivic & Solina 2004, Tables 2-4), the
 * H-like rigid test object, round trips and validation errors.
 */
#include <pcl/superquadric/common/euler_zyz.h>
#include <pcl/superquadric/common/object_model.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "test_paths.h"

using pcl::superquadric::test::sourceDir;

using namespace pcl::superquadric;
using nlohmann::json;

namespace
{
std::string
modelPath (const std::string &file)
{
  return sourceDir () + "/data/models/" + file;
}

ObjectModel
loadOrFail (const std::string &file)
{
  ObjectModel model;
  std::string error;
  EXPECT_TRUE (loadObjectModel (modelPath (file), model, error)) << error;
  EXPECT_TRUE (error.empty ()) << error;
  return model;
}

void
expectVec (const Eigen::Vector3d &v, double x, double y, double z, double tol = 0.0)
{
  EXPECT_NEAR (v[0], x, tol);
  EXPECT_NEAR (v[1], y, tol);
  EXPECT_NEAR (v[2], z, tol);
}

void
expectInterval (const std::optional<Interval> &i, double min, double max)
{
  ASSERT_TRUE (i.has_value ());
  EXPECT_DOUBLE_EQ (i->min, min);
  EXPECT_DOUBLE_EQ (i->max, max);
}

const Joint &
jointOf (const ObjectModel &m, const std::string &child)
{
  const Joint *j = m.parentJoint (child);
  EXPECT_NE (j, nullptr) << child;
  static Joint none;
  return j != nullptr ? *j : none;
}

const PartConstraints &
constraintsOf (const ObjectModel &m, const std::string &part)
{
  static PartConstraints none;
  const auto it = m.constraints.find (part);
  EXPECT_NE (it, m.constraints.end ()) << part;
  return it != m.constraints.end () ? it->second : none;
}

Eigen::Isometry3d
randomPose (std::mt19937 &rng)
{
  std::uniform_real_distribution<double> t (-200.0, 200.0), a (-M_PI, M_PI);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity ();
  pose.linear () = rotationFromEulerZYZ (a (rng), a (rng), a (rng));
  pose.translation () = Eigen::Vector3d (t (rng), t (rng), t (rng));
  return pose;
}

JointAngles
randomAngles (const ObjectModel &m, std::mt19937 &rng)
{
  std::uniform_real_distribution<double> a (-M_PI, M_PI);
  JointAngles angles;
  for (const Joint &j : m.joints)
    angles[j.child] = Eigen::Vector3d (a (rng), a (rng), a (rng));
  return angles;
}

/** Every joint point coincides in world coordinates: c_i + R_i r_ij == c_j + R_j r_ji. */
void
expectJointsCoincide (const ObjectModel &m, const std::vector<Superquadric> &world)
{
  ASSERT_EQ (world.size (), m.parts.size ());
  for (const Joint &j : m.joints)
  {
    const Superquadric &p = world[m.partIndex (j.parent)];
    const Superquadric &c = world[m.partIndex (j.child)];
    const Eigen::Vector3d from_parent = p.getTranslation () + p.getRotation () * j.parent_offset;
    const Eigen::Vector3d from_child = c.getTranslation () + c.getRotation () * j.child_offset;
    EXPECT_LT ((from_parent - from_child).norm (), 1e-9) << j.parent << " -> " << j.child;
    EXPECT_TRUE (c.getRotation ().isUnitary (1e-9));
    EXPECT_NEAR (c.getRotation ().determinant (), 1.0, 1e-9);
  }
}

/** Compare two models; angles (stored in radians, written in degrees) within 1e-12. */
void
expectModelsEqual (const ObjectModel &a, const ObjectModel &b)
{
  EXPECT_EQ (a.name, b.name);
  EXPECT_EQ (a.units, b.units);
  ASSERT_EQ (a.parts.size (), b.parts.size ());
  for (std::size_t i = 0; i < a.parts.size (); ++i)
  {
    EXPECT_EQ (a.parts[i].name, b.parts[i].name);
    EXPECT_EQ (a.parts[i].size, b.parts[i].size);
    EXPECT_EQ (a.parts[i].e1, b.parts[i].e1);
    EXPECT_EQ (a.parts[i].e2, b.parts[i].e2);
  }
  ASSERT_EQ (a.joints.size (), b.joints.size ());
  for (std::size_t i = 0; i < a.joints.size (); ++i)
  {
    const Joint &x = a.joints[i], &y = b.joints[i];
    EXPECT_EQ (x.parent, y.parent);
    EXPECT_EQ (x.child, y.child);
    EXPECT_EQ (x.parent_offset, y.parent_offset);
    EXPECT_EQ (x.child_offset, y.child_offset);
    EXPECT_EQ (x.type, y.type);
    EXPECT_LT ((x.rotation_zyz - y.rotation_zyz).norm (), 1e-12);
    ASSERT_EQ (x.limits.has_value (), y.limits.has_value ());
    if (x.limits)
      for (int k = 0; k < 3; ++k)
      {
        EXPECT_NEAR ((*x.limits)[k].min, (*y.limits)[k].min, 1e-12);
        EXPECT_NEAR ((*x.limits)[k].max, (*y.limits)[k].max, 1e-12);
      }
  }
  EXPECT_EQ (a.central_part, b.central_part);
  EXPECT_EQ (a.search_order, b.search_order);
  ASSERT_EQ (a.constraints.size (), b.constraints.size ());
  for (const auto &kv : a.constraints)
  {
    const auto it = b.constraints.find (kv.first);
    ASSERT_NE (it, b.constraints.end ()) << kv.first;
    const PartConstraints &x = kv.second, &y = it->second;
    auto same = [] (const std::optional<Interval> &p, const std::optional<Interval> &q) {
      return p.has_value () == q.has_value () && (!p || (p->min == q->min && p->max == q->max));
    };
    EXPECT_TRUE (same (x.volume, y.volume)) << kv.first;
    EXPECT_TRUE (same (x.extended_volume, y.extended_volume)) << kv.first;
    EXPECT_EQ (x.extended_distance, y.extended_distance);
    for (int k = 0; k < 3; ++k)
      EXPECT_TRUE (same (x.size[k], y.size[k])) << kv.first << " size " << k;
    for (int k = 0; k < 2; ++k)
      EXPECT_TRUE (same (x.shape[k], y.shape[k])) << kv.first << " shape " << k;
    ASSERT_EQ (x.distances.size (), y.distances.size ());
    for (std::size_t k = 0; k < x.distances.size (); ++k)
    {
      EXPECT_EQ (x.distances[k].other, y.distances[k].other);
      EXPECT_EQ (x.distances[k].distance.min, y.distances[k].distance.min);
      EXPECT_EQ (x.distances[k].distance.max, y.distances[k].distance.max);
    }
  }
  EXPECT_EQ (a.verification.min_real_matches, b.verification.min_real_matches);
  EXPECT_EQ (a.verification.min_connected_matches, b.verification.min_connected_matches);
  EXPECT_EQ (a.verification.max_fit_error, b.verification.max_fit_error);
  EXPECT_EQ (a.verification.max_pole_displacement, b.verification.max_pole_displacement);
  EXPECT_NEAR (a.verification.max_rigid_angle, b.verification.max_rigid_angle, 1e-12);
  EXPECT_EQ (a.verification.score_margin, b.verification.score_margin);
}

/** Sizes a'_1..3 and shapes e'_1..2 along the minimal-inertia ordering (Section 2.5). */
void
inertiaOrdered (const Superquadric &sq, Eigen::Vector3d &sizes, Eigen::Vector2d &shapes)
{
  const Eigen::Vector3d moments = sq.principalMoments ();
  std::array<int, 3> order {0, 1, 2};
  std::stable_sort (order.begin (), order.end (), [&] (int p, int q) { return moments[p] < moments[q]; });
  for (int l = 0; l < 3; ++l)
    sizes[l] = sq.getSize ()[order[l]];
  if (order[0] == 2)
    shapes = Eigen::Vector2d (sq.getEpsilon2 (), sq.getEpsilon1 ());
  else
    shapes = Eigen::Vector2d (sq.getEpsilon1 (), sq.getEpsilon2 ());
}

/** The model in its neutral pose satisfies its own unary and distance constraints. */
void
expectSelfConsistent (const ObjectModel &m)
{
  const std::vector<Superquadric> world = forwardKinematics (m, Eigen::Isometry3d::Identity ());
  for (const auto &kv : m.constraints)
  {
    const int i = m.partIndex (kv.first);
    ASSERT_GE (i, 0);
    const PartConstraints &c = kv.second;
    if (c.volume)
      EXPECT_TRUE (c.volume->contains (world[i].volume ())) << kv.first << " volume " << world[i].volume ();
    Eigen::Vector3d sizes;
    Eigen::Vector2d shapes;
    inertiaOrdered (world[i], sizes, shapes);
    for (int l = 0; l < 3; ++l)
      if (c.size[l])
        EXPECT_TRUE (c.size[l]->contains (sizes[l])) << kv.first << " a'_" << l + 1 << " = " << sizes[l];
    for (int l = 0; l < 2; ++l)
      if (c.shape[l])
        EXPECT_TRUE (c.shape[l]->contains (shapes[l])) << kv.first << " e'_" << l + 1 << " = " << shapes[l];
    for (const DistanceConstraint &d : c.distances)
    {
      const double dist =
          (world[i].getTranslation () - world[m.partIndex (d.other)].getTranslation ()).norm ();
      EXPECT_TRUE (d.distance.contains (dist)) << kv.first << " to " << d.other << ": " << dist;
    }
  }
}

// ---- a small valid model for the validation tests -------------------------------------------------------

json
baseJson ()
{
  return json::parse (R"({
    "format": "pcl_superquadric.object_model", "version": 1, "name": "toy", "units": "mm",
    "description": "test model",
    "parts": [{"name": "body", "a": [10, 8, 20], "e": [0.5, 1.0]},
              {"name": "head", "a": [5, 5, 6], "e": [1.0, 1.0], "paper_index": 3},
              {"name": "arm", "a": [3, 3, 12], "e": [0.2, 1.0]}],
    "central_part": "body",
    "joints": [{"parent": "body", "child": "head", "r_parent": [0, 0, 20], "r_child": [0, 0, -6],
                "type": "flexible", "limits_zyz_deg": [[-180, 180], [0, 45], [-90, 90]]},
               {"parent": "body", "child": "arm", "r_parent": [10, 0, 10], "r_child": [0, 0, 12],
                "type": "rigid", "rotation_zyz_deg": [0, 30, 0]}],
    "search_order": ["body", "head", "arm"],
    "constraints": {"body": {"volume": [1000, 9000], "extended_volume": {"range": [2000, 12000], "distance": 8}},
                    "head": {"volume": [100, 900], "size": [[4, 8], null, [3, 7]], "shape": [null, [0.5, 1.5]],
                             "distance": [{"to": "body", "range": [20, 32]}]},
                    "arm": {"distance": [{"to": "body", "range": [10, 30]}, {"to": "head", "range": [10, 40]}]}},
    "verification": {"min_real_matches": 2, "max_fit_error": 2.5, "max_pole_displacement": {"arm": 4},
                     "max_rigid_angle_deg": 15}
  })");
}

/** Parsing fails, does not throw, leaves the model untouched and names the key path and reason. */
void
expectError (const std::string &text, const std::string &path, const std::string &reason = "")
{
  ObjectModel model;
  model.name = "untouched";
  std::string error;
  bool ok = true;
  EXPECT_NO_THROW (ok = parseObjectModel (text, model, error));
  EXPECT_FALSE (ok);
  EXPECT_EQ (model.name, "untouched");
  EXPECT_NE (error.find (path), std::string::npos) << "expected path '" << path << "' in: " << error;
  if (!reason.empty ())
    EXPECT_NE (error.find (reason), std::string::npos) << "expected reason '" << reason << "' in: " << error;
}

void
expectJsonError (const json &j, const std::string &path, const std::string &reason = "")
{
  expectError (j.dump (), path, reason);
}
} // namespace

// ---- the figurine (Tables 2-4) ---------------------------------------------------------------------------

TEST (FigurineModel, LoadsWithPaperNumbering)
{
  const ObjectModel m = loadOrFail ("figurine.json");
  EXPECT_EQ (m.name, "figurine");
  EXPECT_EQ (m.units, "mm");
  const std::vector<std::string> names {"head",        "torso",   "upper_arm_1", "thigh_1",   "upper_arm_2",
                                        "thigh_2",     "forearm_1", "forearm_2", "shank_1",   "shank_2"};
  ASSERT_EQ (m.parts.size (), names.size ());
  for (std::size_t i = 0; i < names.size (); ++i)
  {
    EXPECT_EQ (m.parts[i].name, names[i]);
    EXPECT_EQ (m.partIndex (names[i]), static_cast<int> (i));
  }
  EXPECT_EQ (m.partIndex ("hand"), -1);
  EXPECT_EQ (m.central_part, "torso");
  EXPECT_EQ (m.parentJoint ("torso"), nullptr);
}

TEST (FigurineModel, Table2SizesAndShapes)
{
  const ObjectModel m = loadOrFail ("figurine.json");
  ASSERT_EQ (m.parts.size (), 10u);
  struct Row
  {
    std::vector<int> indices;
    double a1, a2, a3, e1, e2;
  };
  const std::vector<Row> table2 {{{0}, 8, 8, 10, 0.7, 1.0},    {{1}, 14, 10, 15, 0.3, 0.9},
                                 {{2, 4}, 5, 5, 13, 0.1, 1.0}, {{3, 5}, 7, 7, 17, 0.3, 1.0},
                                 {{6, 7}, 5, 5, 10, 0.1, 1.0}, {{8, 9}, 6, 6, 17, 0.3, 1.0}};
  for (const Row &row : table2)
    for (int i : row.indices)
    {
      SCOPED_TRACE (m.parts[i].name);
      expectVec (m.parts[i].size, row.a1, row.a2, row.a3);
      EXPECT_DOUBLE_EQ (m.parts[i].e1, row.e1);
      EXPECT_DOUBLE_EQ (m.parts[i].e2, row.e2);
    }
}

TEST (FigurineModel, Table2VolumesWithinOnePercent)
{
  const ObjectModel m = loadOrFail ("figurine.json");
  ASSERT_EQ (m.parts.size (), 10u);
  const double volume[10] = {3185, 13077, 2027, 4995, 2027, 4995, 1559, 1559, 3670, 3670};
  for (int i = 0; i < 10; ++i)
  {
    const ModelPart &p = m.parts[i];
    const double v = Superquadric (p.size, p.e1, p.e2).volume ();
    EXPECT_NEAR (v, volume[i], 0.01 * volume[i]) << p.name;
  }
}

TEST (FigurineModel, Table2JointPositions)
{
  const ObjectModel m = loadOrFail ("figurine.json");
  ASSERT_EQ (m.joints.size (), 9u);
  struct Row
  {
    std::string parent, child;
    Eigen::Vector3d r_ij, r_ji;
  };
  const std::vector<Row> rows {
      {"torso", "head", {0, 0, 15}, {0, 0, -10}},          // r_10, r_01
      {"torso", "upper_arm_1", {15, 0, 8}, {0, 0, 7}},     // r_12, r_21
      {"torso", "thigh_1", {5, 0, -22}, {0, 0, 7}},        // r_13, r_31
      {"torso", "upper_arm_2", {-15, 0, 8}, {0, 0, 7}},    // r_14, r_41
      {"torso", "thigh_2", {-5, 0, -22}, {0, 0, 7}},       // r_15, r_51
      {"upper_arm_1", "forearm_1", {0, 0, -9}, {0, 0, 10}}, // r_26, r_62
      {"upper_arm_2", "forearm_2", {0, 0, -9}, {0, 0, 10}}, // r_47, r_74
      {"thigh_1", "shank_1", {0, 0, -14}, {0, 0, 17}},     // r_38, r_83
      {"thigh_2", "shank_2", {0, 0, -14}, {0, 0, 17}}};    // r_59, r_95
  for (const Row &row : rows)
  {
    SCOPED_TRACE (row.child);
    const Joint &j = jointOf (m, row.child);
    EXPECT_EQ (j.parent, row.parent);
    EXPECT_EQ (j.parent_offset, row.r_ij);
    EXPECT_EQ (j.child_offset, row.r_ji);
    EXPECT_EQ (j.type, JointType::FLEXIBLE);
    EXPECT_FALSE (j.limits.has_value ()); // the paper gives no joint limits
  }
}

TEST (FigurineModel, Table3SearchOrderAndConstraints)
{
  const ObjectModel m = loadOrFail ("figurine.json");
  const std::vector<std::string> order {"head",    "torso",   "upper_arm_1", "upper_arm_2", "thigh_1",
                                        "thigh_2", "forearm_1", "forearm_2", "shank_1",     "shank_2"};
  EXPECT_EQ (m.search_order, order);
  ASSERT_EQ (m.constraints.size (), 10u);

  // Head: V, S_1..3, H_1..2, no distances.
  const PartConstraints &head = constraintsOf (m, "head");
  expectInterval (head.volume, 1000, 6000);
  EXPECT_FALSE (head.extended_volume.has_value ());
  expectInterval (head.size[0], 6.5, 15);
  expectInterval (head.size[1], 5, 11);
  expectInterval (head.size[2], 3, 9);
  expectInterval (head.shape[0], 0.5, 1.4);
  expectInterval (head.shape[1], 0.4, 1.5);
  EXPECT_TRUE (head.distances.empty ());

  // Torso: V, V' with S_1 = 12, D_{1,0}.
  const PartConstraints &torso = constraintsOf (m, "torso");
  expectInterval (torso.volume, 3500, 14000);
  expectInterval (torso.extended_volume, 5500, 20000);
  EXPECT_DOUBLE_EQ (torso.extended_distance, 12);
  ASSERT_EQ (torso.distances.size (), 1u);
  EXPECT_EQ (torso.distances[0].other, "head");
  EXPECT_DOUBLE_EQ (torso.distances[0].distance.min, 16);
  EXPECT_DOUBLE_EQ (torso.distances[0].distance.max, 27);

  struct Row
  {
    std::string part, other;
    double vmin, vmax, dmin, dmax;
  };
  const std::vector<Row> rows {{"upper_arm_1", "torso", 300, 6500, 14, 31}, {"upper_arm_2", "torso", 300, 6500, 14, 31},
                               {"thigh_1", "torso", 500, 8000, 20, 34},     {"thigh_2", "torso", 500, 8000, 20, 34},
                               {"forearm_1", "upper_arm_1", 300, 3500, 7, 23},
                               {"forearm_2", "upper_arm_2", 300, 3500, 7, 23},
                               {"shank_1", "thigh_1", 300, 4000, 9, 38},    {"shank_2", "thigh_2", 300, 4000, 9, 38}};
  for (const Row &row : rows)
  {
    SCOPED_TRACE (row.part);
    const PartConstraints &c = constraintsOf (m, row.part);
    expectInterval (c.volume, row.vmin, row.vmax);
    EXPECT_FALSE (c.extended_volume.has_value ());
    for (const auto &s : c.size)
      EXPECT_FALSE (s.has_value ());
    for (const auto &h : c.shape)
      EXPECT_FALSE (h.has_value ());
    ASSERT_EQ (c.distances.size (), 1u);
    EXPECT_EQ (c.distances[0].other, row.other);
    EXPECT_DOUBLE_EQ (c.distances[0].distance.min, row.dmin);
    EXPECT_DOUBLE_EQ (c.distances[0].distance.max, row.dmax);
  }
}

TEST (FigurineModel, Table4Verification)
{
  const ObjectModel m = loadOrFail ("figurine.json");
  EXPECT_EQ (m.verification.min_real_matches, 5);
  EXPECT_DOUBLE_EQ (m.verification.max_fit_error, 2.5);
  const std::map<std::string, double> d {{"torso", 3},     {"upper_arm_1", 11}, {"thigh_1", 11},
                                         {"upper_arm_2", 11}, {"thigh_2", 11},  {"forearm_1", 6},
                                         {"forearm_2", 6}, {"shank_1", 7},     {"shank_2", 7}};
  EXPECT_EQ (m.verification.max_pole_displacement, d);
  EXPECT_EQ (m.verification.max_pole_displacement.count ("head"), 0u); // reliable: checked with E
}

TEST (FigurineModel, NeutralPoseSatisfiesItsConstraints)
{
  expectSelfConsistent (loadOrFail ("figurine.json"));
}

TEST (FigurineModel, NeutralPoseStandsUpright)
{
  const ObjectModel m = loadOrFail ("figurine.json");
  const std::vector<Superquadric> w = forwardKinematics (m, Eigen::Isometry3d::Identity ());
  ASSERT_EQ (w.size (), 10u);
  auto c = [&] (const std::string &n) { return w[m.partIndex (n)].getTranslation (); };
  expectVec (c ("torso"), 0, 0, 0, 1e-12);
  expectVec (c ("head"), 0, 0, 25, 1e-12);
  expectVec (c ("upper_arm_1"), 15, 0, 1, 1e-12);
  expectVec (c ("upper_arm_2"), -15, 0, 1, 1e-12);
  expectVec (c ("thigh_1"), 5, 0, -29, 1e-12);
  expectVec (c ("forearm_1"), 15, 0, -18, 1e-12);
  expectVec (c ("shank_2"), -5, 0, -60, 1e-12);
  EXPECT_GT (c ("head").z (), c ("torso").z ());
  for (const char *side : {"_1", "_2"})
  {
    const std::string s = side;
    EXPECT_LT (c ("thigh" + s).z (), c ("torso").z ());
    EXPECT_LT (c ("shank" + s).z (), c ("thigh" + s).z ());
    EXPECT_LT (c ("forearm" + s).z (), c ("upper_arm" + s).z ());
  }
  EXPECT_GT (c ("upper_arm_1").x (), m.parts[1].size.x ()); // outside the torso, one on each side
  EXPECT_LT (c ("upper_arm_2").x (), -m.parts[1].size.x ());
  for (const Superquadric &sq : w) // neutral pose: every part keeps the object's orientation
    EXPECT_TRUE (sq.getRotation ().isIdentity (1e-12));
}

// ---- the H-like object ---------------------------------------------------------------------------------

TEST (HObjectModel, Loads)
{
  const ObjectModel m = loadOrFail ("h_object.json");
  ASSERT_EQ (m.parts.size (), 3u);
  EXPECT_EQ (m.central_part, "A");
  EXPECT_EQ (m.search_order, (std::vector<std::string> {"A", "B", "C"}));
  ASSERT_EQ (m.joints.size (), 2u);
  for (const Joint &j : m.joints)
  {
    EXPECT_EQ (j.type, JointType::RIGID);
    EXPECT_GT (j.rotation_zyz.norm (), 1e-3); // slightly tilted
    EXPECT_LT (j.rotation_zyz.norm (), 15.0 * M_PI / 180.0);
  }
  for (const ModelPart &p : m.parts)
  {
    const PartConstraints &c = constraintsOf (m, p.name);
    EXPECT_TRUE (c.volume.has_value ()) << p.name;
    for (const auto &s : c.size)
      EXPECT_TRUE (s.has_value ()) << p.name;
    for (const auto &h : c.shape)
      EXPECT_TRUE (h.has_value ()) << p.name;
  }
  EXPECT_EQ (constraintsOf (m, "B").distances.size (), 1u);
  EXPECT_EQ (constraintsOf (m, "C").distances.size (), 2u);
  EXPECT_EQ (m.verification.min_real_matches, 2);
  EXPECT_DOUBLE_EQ (m.verification.max_fit_error, 2.5);
  EXPECT_TRUE (m.verification.max_pole_displacement.empty ());
  EXPECT_NEAR (m.verification.max_rigid_angle, 4.0 * M_PI / 180.0, 1e-15);
  // A is the cylinder (e2 = 1), B and C are blocks.
  EXPECT_DOUBLE_EQ (m.parts[0].e2, 1.0);
  EXPECT_LT (m.parts[1].e2, 0.2);
  EXPECT_LT (m.parts[2].e2, 0.2);
}

TEST (HObjectModel, NeutralPoseSatisfiesItsConstraints)
{
  expectSelfConsistent (loadOrFail ("h_object.json"));
}

TEST (HObjectModel, RigidJointsIgnoreGivenAngles)
{
  const ObjectModel m = loadOrFail ("h_object.json");
  std::mt19937 rng (7);
  for (int trial = 0; trial < 20; ++trial)
  {
    const Eigen::Isometry3d pose = randomPose (rng);
    const std::vector<Superquadric> neutral = forwardKinematics (m, pose);
    const std::vector<Superquadric> moved = forwardKinematics (m, pose, randomAngles (m, rng));
    ASSERT_EQ (neutral.size (), moved.size ());
    for (std::size_t i = 0; i < neutral.size (); ++i)
    {
      EXPECT_LT ((neutral[i].getTranslation () - moved[i].getTranslation ()).norm (), 1e-12);
      EXPECT_TRUE (neutral[i].getRotation ().isApprox (moved[i].getRotation (), 1e-12));
    }
    // B is tilted against A by the rigid rotation.
    const Eigen::Matrix3d rel = neutral[0].getRotation ().transpose () * neutral[1].getRotation ();
    EXPECT_TRUE (rel.isApprox (rotationFromEulerZYZ (m.joints[0].rotation_zyz), 1e-12));
  }
}

// ---- forward kinematics -------------------------------------------------------------------------------

TEST (ForwardKinematics, JointPointsCoincideForRandomPoses)
{
  std::mt19937 rng (42);
  ObjectModel base;
  std::string error;
  ASSERT_TRUE (parseObjectModel (baseJson ().dump (), base, error)) << error;
  for (const ObjectModel &m : {loadOrFail ("figurine.json"), loadOrFail ("h_object.json"), base})
    for (int trial = 0; trial < 50; ++trial)
    {
      SCOPED_TRACE (m.name + " trial " + std::to_string (trial));
      const Eigen::Isometry3d pose = randomPose (rng);
      const std::vector<Superquadric> w = forwardKinematics (m, pose, randomAngles (m, rng));
      expectJointsCoincide (m, w);
      const Superquadric &central = w[m.partIndex (m.central_part)];
      EXPECT_LT ((central.getTranslation () - pose.translation ()).norm (), 1e-12);
      EXPECT_TRUE (central.getRotation ().isApprox (pose.linear (), 1e-12));
      for (std::size_t i = 0; i < w.size (); ++i)
      {
        EXPECT_EQ (w[i].getSize (), m.parts[i].size);
        EXPECT_EQ (w[i].getEpsilon1 (), m.parts[i].e1);
        EXPECT_EQ (w[i].getEpsilon2 (), m.parts[i].e2);
      }
    }
}

TEST (ForwardKinematics, FlexibleChildRotationIsParentTimesJoint)
{
  const ObjectModel m = loadOrFail ("figurine.json");
  JointAngles angles;
  angles["upper_arm_1"] = Eigen::Vector3d (0.3, 0.7, -0.2);
  angles["forearm_1"] = Eigen::Vector3d (-0.5, 1.1, 0.4);
  angles["no_such_part"] = Eigen::Vector3d (1, 1, 1); // ignored
  std::mt19937 rng (3);
  const Eigen::Isometry3d pose = randomPose (rng);
  const std::vector<Superquadric> w = forwardKinematics (m, pose, angles);
  const Eigen::Matrix3d r_arm = pose.linear () * rotationFromEulerZYZ (angles["upper_arm_1"]);
  EXPECT_TRUE (w[m.partIndex ("upper_arm_1")].getRotation ().isApprox (r_arm, 1e-12));
  EXPECT_TRUE (
      w[m.partIndex ("forearm_1")].getRotation ().isApprox (r_arm * rotationFromEulerZYZ (angles["forearm_1"]), 1e-12));
  // Unlisted joints stay at zero.
  EXPECT_TRUE (w[m.partIndex ("head")].getRotation ().isApprox (pose.linear (), 1e-12));
  expectJointsCoincide (m, w);
}

// ---- round trip -----------------------------------------------------------------------------------------

TEST (ObjectModelJson, RoundTripEqual)
{
  ObjectModel base;
  std::string error;
  ASSERT_TRUE (parseObjectModel (baseJson ().dump (), base, error)) << error;
  for (const ObjectModel &m : {loadOrFail ("figurine.json"), loadOrFail ("h_object.json"), base})
  {
    SCOPED_TRACE (m.name);
    const std::string text = toJson (m);
    ASSERT_FALSE (text.empty ());
    ObjectModel back;
    ASSERT_TRUE (parseObjectModel (text, back, error)) << error << "\n" << text;
    expectModelsEqual (m, back);
    // A second trip is stable.
    ObjectModel again;
    ASSERT_TRUE (parseObjectModel (toJson (back), again, error)) << error;
    expectModelsEqual (back, again);
  }
}

TEST (ObjectModelJson, BaseModelParsesAsDocumented)
{
  ObjectModel m;
  std::string error = "stale";
  ASSERT_TRUE (parseObjectModel (baseJson ().dump (), m, error)) << error;
  EXPECT_TRUE (error.empty ());
  const Joint &head = jointOf (m, "head");
  ASSERT_TRUE (head.limits.has_value ());
  EXPECT_NEAR ((*head.limits)[1].max, M_PI / 4.0, 1e-15);
  const Joint &arm = jointOf (m, "arm");
  EXPECT_EQ (arm.type, JointType::RIGID);
  EXPECT_NEAR (arm.rotation_zyz[1], M_PI / 6.0, 1e-15);
  const PartConstraints &h = constraintsOf (m, "head");
  expectInterval (h.size[0], 4, 8);
  EXPECT_FALSE (h.size[1].has_value ()); // null: unconstrained
  EXPECT_FALSE (h.shape[0].has_value ());
  expectInterval (h.shape[1], 0.5, 1.5);
  EXPECT_NEAR (m.verification.max_rigid_angle, 15.0 * M_PI / 180.0, 1e-15);
  // Optional sections may be left out.
  json j = baseJson ();
  j.erase ("constraints");
  j.erase ("verification");
  j.erase ("description");
  j["joints"][1].erase ("rotation_zyz_deg");
  j["joints"][0].erase ("limits_zyz_deg");
  ASSERT_TRUE (parseObjectModel (j.dump (), m, error)) << error;
  EXPECT_TRUE (m.constraints.empty ());
  EXPECT_EQ (m.verification.min_real_matches, 1);
  // Other units.
  for (const char *u : {"cm", "m"})
  {
    j["units"] = u;
    ASSERT_TRUE (parseObjectModel (j.dump (), m, error)) << error;
    EXPECT_EQ (m.units, u);
  }
}

// ---- validation errors: one test per case -------------------------------------------------------------

TEST (ObjectModelValidation, MissingFormat)
{
  json j = baseJson ();
  j.erase ("format");
  expectJsonError (j, "format", "missing");
}

TEST (ObjectModelValidation, WrongFormat)
{
  json j = baseJson ();
  j["format"] = "something.else";
  expectJsonError (j, "format", "pcl_superquadric.object_model");
}

TEST (ObjectModelValidation, MissingVersion)
{
  json j = baseJson ();
  j.erase ("version");
  expectJsonError (j, "version", "missing");
}

TEST (ObjectModelValidation, WrongVersion)
{
  json j = baseJson ();
  j["version"] = 2;
  expectJsonError (j, "version", "unsupported");
  j["version"] = "1";
  expectJsonError (j, "version", "integer");
  j["version"] = 1.5;
  expectJsonError (j, "version", "integer");
}

TEST (ObjectModelValidation, MissingName)
{
  json j = baseJson ();
  j.erase ("name");
  expectJsonError (j, "name", "missing");
}

TEST (ObjectModelValidation, UnknownUnits)
{
  json j = baseJson ();
  j["units"] = "inch";
  expectJsonError (j, "units", "'inch'");
  j["units"] = 1;
  expectJsonError (j, "units", "string");
}

TEST (ObjectModelValidation, UnknownTopLevelKey)
{
  json j = baseJson ();
  j["serach_order"] = j["search_order"];
  expectJsonError (j, "serach_order", "unknown key");
}

TEST (ObjectModelValidation, UnknownNestedKeys)
{
  json j = baseJson ();
  j["parts"][1]["colour"] = "red";
  expectJsonError (j, "parts[1].colour", "unknown key");
  j = baseJson ();
  j["joints"][0]["limit"] = 1;
  expectJsonError (j, "joints[0].limit", "unknown key");
  j = baseJson ();
  j["constraints"]["body"]["volum"] = json::array ({1, 2});
  expectJsonError (j, "constraints.body.volum", "unknown key");
  j = baseJson ();
  j["verification"]["P"] = 2;
  expectJsonError (j, "verification.P", "unknown key");
  j = baseJson ();
  j["constraints"]["head"]["distance"][0]["tu"] = "body";
  expectJsonError (j, "constraints.head.distance[0].tu", "unknown key");
}

TEST (ObjectModelValidation, MissingPartKey)
{
  json j = baseJson ();
  j["parts"][2].erase ("a");
  expectJsonError (j, "parts[2].a", "missing");
  j = baseJson ();
  j["parts"][0].erase ("name");
  expectJsonError (j, "parts[0].name", "missing");
}

TEST (ObjectModelValidation, IllTypedKeys)
{
  json j = baseJson ();
  j["parts"][0]["a"] = "big";
  expectJsonError (j, "parts[0].a", "array");
  j = baseJson ();
  j["parts"][0]["a"] = json::array ({1, 2});
  expectJsonError (j, "parts[0].a", "3");
  j = baseJson ();
  j["parts"][0]["a"][1] = "8";
  expectJsonError (j, "parts[0].a[1]", "number");
  j = baseJson ();
  j["parts"][1]["name"] = 5;
  expectJsonError (j, "parts[1].name", "string");
  j = baseJson ();
  j["parts"] = json::object ();
  expectJsonError (j, "parts", "array");
  j = baseJson ();
  j["joints"][0]["r_child"] = nullptr;
  expectJsonError (j, "joints[0].r_child", "array");
  j = baseJson ();
  j["constraints"]["body"]["volume"] = 5;
  expectJsonError (j, "constraints.body.volume", "interval");
  j = baseJson ();
  j["verification"]["max_fit_error"] = "2.5";
  expectJsonError (j, "verification.max_fit_error", "number");
  j = baseJson ();
  j["parts"][1]["paper_index"] = -1;
  expectJsonError (j, "parts[1].paper_index", "negative");
}

TEST (ObjectModelValidation, EmptyParts)
{
  json j = baseJson ();
  j["parts"] = json::array ();
  expectJsonError (j, "parts", "at least one");
}

TEST (ObjectModelValidation, DuplicatePartName)
{
  json j = baseJson ();
  j["parts"][2]["name"] = "head";
  expectJsonError (j, "parts[2].name", "duplicate part name 'head'");
}

TEST (ObjectModelValidation, NonPositiveSize)
{
  json j = baseJson ();
  j["parts"][1]["a"][2] = 0;
  expectJsonError (j, "parts[1].a[2]", "positive");
  j["parts"][1]["a"][2] = -3;
  expectJsonError (j, "parts[1].a[2]", "positive");
}

TEST (ObjectModelValidation, ShapeExponentOutOfRange)
{
  json j = baseJson ();
  j["parts"][0]["e"][0] = 0;
  expectJsonError (j, "parts[0].e[0]", "(0, 2]");
  j["parts"][0]["e"][0] = 0.5;
  j["parts"][0]["e"][1] = 2.01;
  expectJsonError (j, "parts[0].e[1]", "(0, 2]");
  j["parts"][0]["e"][1] = -1;
  expectJsonError (j, "parts[0].e[1]", "(0, 2]");
}

TEST (ObjectModelValidation, UnknownPartInJointChild)
{
  json j = baseJson ();
  j["joints"][1]["child"] = "hand";
  expectJsonError (j, "joints[1].child", "unknown part 'hand'");
}

TEST (ObjectModelValidation, UnknownPartInJointParent)
{
  json j = baseJson ();
  j["joints"][0]["parent"] = "neck";
  expectJsonError (j, "joints[0].parent", "unknown part 'neck'");
}

TEST (ObjectModelValidation, UnknownJointType)
{
  json j = baseJson ();
  j["joints"][0]["type"] = "ball";
  expectJsonError (j, "joints[0].type", "'ball'");
}

TEST (ObjectModelValidation, RotationOnFlexibleJointAndLimitsOnRigidJoint)
{
  json j = baseJson ();
  j["joints"][0]["rotation_zyz_deg"] = json::array ({0, 1, 0});
  expectJsonError (j, "joints[0].rotation_zyz_deg", "rigid");
  j = baseJson ();
  j["joints"][1]["limits_zyz_deg"] = j["joints"][0]["limits_zyz_deg"];
  expectJsonError (j, "joints[1].limits_zyz_deg", "flexible");
}

TEST (ObjectModelValidation, PartIsChildOfTwoJoints)
{
  json j = baseJson ();
  j["joints"].push_back ({{"parent", "arm"}, {"child", "head"}, {"r_parent", {0, 0, 1}}, {"r_child", {0, 0, 1}},
                          {"type", "flexible"}});
  expectJsonError (j, "joints[2].child", "already the child of joints[0]");
}

TEST (ObjectModelValidation, JointCycle)
{
  json j = baseJson ();
  j["parts"].push_back ({{"name", "leg"}, {"a", {1, 1, 1}}, {"e", {1, 1}}});
  j["search_order"].push_back ("leg");
  // arm -> leg -> arm: a cycle that is not connected to the central part.
  j["joints"][1] = {{"parent", "leg"}, {"child", "arm"}, {"r_parent", {0, 0, 1}}, {"r_child", {0, 0, 1}},
                    {"type", "flexible"}};
  j["joints"].push_back ({{"parent", "arm"}, {"child", "leg"}, {"r_parent", {0, 0, 1}}, {"r_child", {0, 0, 1}},
                          {"type", "flexible"}});
  expectJsonError (j, "parts[2]", "not connected to the central part 'body'");
  expectJsonError (j, "parts[2]", "cycle");
}

TEST (ObjectModelValidation, SelfJoint)
{
  json j = baseJson ();
  j["joints"][1]["parent"] = "arm";
  expectJsonError (j, "joints[1].child", "itself");
}

TEST (ObjectModelValidation, PartNotConnected)
{
  json j = baseJson ();
  j["joints"].erase (1);
  expectJsonError (j, "parts[2]", "'arm' is not connected to the central part");
}

TEST (ObjectModelValidation, MissingCentralPart)
{
  json j = baseJson ();
  j.erase ("central_part");
  expectJsonError (j, "central_part", "missing");
}

TEST (ObjectModelValidation, UnknownCentralPart)
{
  json j = baseJson ();
  j["central_part"] = "torso";
  expectJsonError (j, "central_part", "unknown part 'torso'");
}

TEST (ObjectModelValidation, CentralPartIsAChild)
{
  json j = baseJson ();
  j["joints"][0]["parent"] = "head";
  j["joints"][0]["child"] = "body";
  expectJsonError (j, "joints[0].child", "central part 'body'");
}

TEST (ObjectModelValidation, MissingSearchOrder)
{
  json j = baseJson ();
  j.erase ("search_order");
  expectJsonError (j, "search_order", "missing");
}

TEST (ObjectModelValidation, SearchOrderNotAPermutation)
{
  json j = baseJson ();
  j["search_order"] = {"body", "head"};
  expectJsonError (j, "search_order", "'arm' is missing");
  j["search_order"] = {"body", "head", "head"};
  expectJsonError (j, "search_order[2]", "listed twice");
  j["search_order"] = {"body", "head", "arm", "leg"};
  expectJsonError (j, "search_order[3]", "unknown part 'leg'");
  j["search_order"] = {"body", "head", 3};
  expectJsonError (j, "search_order[2]", "string");
}

TEST (ObjectModelValidation, UnknownPartAsConstraintsKey)
{
  json j = baseJson ();
  j["constraints"]["tail"] = {{"volume", {1, 2}}};
  expectJsonError (j, "constraints.tail", "unknown part 'tail'");
}

TEST (ObjectModelValidation, UnknownPartInDistance)
{
  json j = baseJson ();
  j["constraints"]["arm"]["distance"][1]["to"] = "hand";
  expectJsonError (j, "constraints.arm.distance[1].to", "unknown part 'hand'");
}

TEST (ObjectModelValidation, DistanceToLaterPart)
{
  json j = baseJson ();
  j["constraints"]["head"]["distance"][0]["to"] = "arm";
  expectJsonError (j, "constraints.head.distance[0].to", "does not come before 'head' in search_order");
  j["constraints"]["head"]["distance"][0]["to"] = "head";
  expectJsonError (j, "constraints.head.distance[0].to", "does not come before");
}

TEST (ObjectModelValidation, DuplicateDistance)
{
  json j = baseJson ();
  j["constraints"]["arm"]["distance"][1]["to"] = "body";
  expectJsonError (j, "constraints.arm.distance[1].to", "duplicate");
}

TEST (ObjectModelValidation, UnknownPartInPoleDisplacement)
{
  json j = baseJson ();
  j["verification"]["max_pole_displacement"]["leg"] = 3;
  expectJsonError (j, "verification.max_pole_displacement.leg", "unknown part 'leg'");
}

TEST (ObjectModelValidation, MinGreaterThanMax)
{
  json j = baseJson ();
  j["constraints"]["body"]["volume"] = {9000, 1000};
  expectJsonError (j, "constraints.body.volume", "min > max");
  j = baseJson ();
  j["constraints"]["body"]["extended_volume"]["range"] = {3, 2};
  expectJsonError (j, "constraints.body.extended_volume.range", "min > max");
  j = baseJson ();
  j["constraints"]["head"]["size"][2] = {7, 3};
  expectJsonError (j, "constraints.head.size[2]", "min > max");
  j = baseJson ();
  j["constraints"]["head"]["shape"][1] = {1.5, 0.5};
  expectJsonError (j, "constraints.head.shape[1]", "min > max");
  j = baseJson ();
  j["constraints"]["head"]["distance"][0]["range"] = {32, 20};
  expectJsonError (j, "constraints.head.distance[0].range", "min > max");
  j = baseJson ();
  j["joints"][0]["limits_zyz_deg"][1] = {45, 0};
  expectJsonError (j, "joints[0].limits_zyz_deg[1]", "min > max");
}

TEST (ObjectModelValidation, MalformedInterval)
{
  json j = baseJson ();
  j["constraints"]["head"]["size"] = {{4, 8}, {1, 2, 3}, nullptr};
  expectJsonError (j, "constraints.head.size[1]", "interval");
  j = baseJson ();
  j["constraints"]["head"]["shape"] = json::array ({json::array ({1, 2})});
  expectJsonError (j, "constraints.head.shape", "2");
  j = baseJson ();
  j["joints"][0]["limits_zyz_deg"] = {{0, 1}, {0, 1}};
  expectJsonError (j, "joints[0].limits_zyz_deg", "3");
}

TEST (ObjectModelValidation, NegativeDistances)
{
  json j = baseJson ();
  j["constraints"]["head"]["distance"][0]["range"] = {-1, 20};
  expectJsonError (j, "constraints.head.distance[0].range[0]", "negative");
  j = baseJson ();
  j["constraints"]["body"]["extended_volume"]["distance"] = -8;
  expectJsonError (j, "constraints.body.extended_volume.distance", "positive");
  j = baseJson ();
  j["verification"]["max_pole_displacement"]["arm"] = -0.5;
  expectJsonError (j, "verification.max_pole_displacement.arm", "negative");
  j = baseJson ();
  j["constraints"]["body"]["volume"] = {-10, 10};
  expectJsonError (j, "constraints.body.volume[0]", "negative");
  j = baseJson ();
  j["constraints"]["body"]["extended_volume"].erase ("distance");
  expectJsonError (j, "constraints.body.extended_volume.distance", "missing");
}

TEST (ObjectModelValidation, MinRealMatchesOutOfRange)
{
  json j = baseJson ();
  j["verification"]["min_real_matches"] = 0;
  expectJsonError (j, "verification.min_real_matches", "[1, 3]");
  j["verification"]["min_real_matches"] = 4;
  expectJsonError (j, "verification.min_real_matches", "[1, 3]");
  j["verification"]["min_real_matches"] = -1;
  expectJsonError (j, "verification.min_real_matches", "[1, 3]");
  j["verification"]["min_real_matches"] = 2.5;
  expectJsonError (j, "verification.min_real_matches", "integer");
  j["verification"]["min_real_matches"] = 1e30;
  expectJsonError (j, "verification.min_real_matches", "integer");
  j["verification"]["min_real_matches"] = 18446744073709551615ull;
  expectJsonError (j, "verification.min_real_matches", "range");
}

TEST (ObjectModelValidation, MinConnectedMatches)
{
  // Absent: 0, not checked (the paper's verification); present: an integer in [0, P].
  ObjectModel m;
  std::string error;
  json j = baseJson ();
  ASSERT_TRUE (parseObjectModel (j.dump (), m, error)) << error;
  EXPECT_EQ (m.verification.min_connected_matches, 0);
  j["verification"]["min_connected_matches"] = 2;
  ASSERT_TRUE (parseObjectModel (j.dump (), m, error)) << error;
  EXPECT_EQ (m.verification.min_connected_matches, 2);
  // Written back only when set, and read back equal.
  ObjectModel back;
  ASSERT_TRUE (parseObjectModel (toJson (m), back, error)) << error;
  EXPECT_EQ (back.verification.min_connected_matches, 2);
  EXPECT_NE (toJson (m).find ("\"min_connected_matches\": 2"), std::string::npos);
  m.verification.min_connected_matches = 0;
  EXPECT_EQ (toJson (m).find ("min_connected_matches"), std::string::npos);
  // P = 2 in the base model.
  for (const auto &bad : std::vector<std::pair<json, std::string>> {{3, "[0, 2]"}, {-1, "[0, 2]"}, {1.5, "integer"}})
  {
    j["verification"]["min_connected_matches"] = bad.first;
    expectJsonError (j, "verification.min_connected_matches", bad.second);
  }
}

TEST (ObjectModelValidation, ScoreMargin)
{
  // Absent: 1, no score threshold (the paper's verification); present: a number in [0, 1], as ModelLearning writes.
  ObjectModel m;
  std::string error;
  json j = baseJson ();
  ASSERT_TRUE (parseObjectModel (j.dump (), m, error)) << error;
  EXPECT_EQ (m.verification.score_margin, 1.0);
  EXPECT_EQ (toJson (m).find ("score_margin"), std::string::npos);
  j["verification"]["score_margin"] = 0.5;
  ASSERT_TRUE (parseObjectModel (j.dump (), m, error)) << error;
  EXPECT_EQ (m.verification.score_margin, 0.5);
  ObjectModel back;
  ASSERT_TRUE (parseObjectModel (toJson (m), back, error)) << error;
  EXPECT_EQ (back.verification.score_margin, 0.5);
  for (const auto &bad : std::vector<std::pair<json, std::string>> {{-0.1, "[0, 1]"}, {1.5, "[0, 1]"}, {"half", "number"}})
  {
    j["verification"]["score_margin"] = bad.first;
    expectJsonError (j, "verification.score_margin", bad.second);
  }
}

TEST (ObjectModelValidation, OpenJointSamples)
{
  // Absent: 0, open joints not checked; present: an integer in [0, 1000], written back only when above 0.
  ObjectModel m;
  std::string error;
  json j = baseJson ();
  ASSERT_TRUE (parseObjectModel (j.dump (), m, error)) << error;
  EXPECT_EQ (m.verification.open_joint_samples, 0);
  EXPECT_EQ (toJson (m).find ("open_joint_samples"), std::string::npos);
  j["verification"]["open_joint_samples"] = 3;
  ASSERT_TRUE (parseObjectModel (j.dump (), m, error)) << error;
  EXPECT_EQ (m.verification.open_joint_samples, 3);
  ObjectModel back;
  ASSERT_TRUE (parseObjectModel (toJson (m), back, error)) << error;
  EXPECT_EQ (back.verification.open_joint_samples, 3);
  for (const auto &bad : std::vector<std::pair<json, std::string>> {{-1, "[0, 1000]"}, {1001, "[0, 1000]"}, {2.5, "integer"}, {"three", "integer"}})
  {
    j["verification"]["open_joint_samples"] = bad.first;
    expectJsonError (j, "verification.open_joint_samples", bad.second);
  }
}

TEST (ObjectModelValidation, UpAxis)
{
  // Absent: no up-axis check; present: a non-zero vector (normalised) and optionally the angle limit in degrees.
  ObjectModel m;
  std::string error;
  json j = baseJson ();
  ASSERT_TRUE (parseObjectModel (j.dump (), m, error)) << error;
  EXPECT_FALSE (m.verification.up_axis.has_value ());
  EXPECT_EQ (toJson (m).find ("up_axis"), std::string::npos);
  j["verification"]["up_axis"] = {0, 0, 2};
  ASSERT_TRUE (parseObjectModel (j.dump (), m, error)) << error;
  ASSERT_TRUE (m.verification.up_axis.has_value ());
  EXPECT_NEAR ((*m.verification.up_axis - Eigen::Vector3d::UnitZ ()).norm (), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ (m.verification.max_up_angle, M_PI); // no limit given: 180 degrees
  j["verification"]["max_up_angle_deg"] = 12.5;
  ASSERT_TRUE (parseObjectModel (j.dump (), m, error)) << error;
  EXPECT_NEAR (m.verification.max_up_angle, 12.5 * M_PI / 180.0, 1e-12);
  ObjectModel back;
  ASSERT_TRUE (parseObjectModel (toJson (m), back, error)) << error;
  ASSERT_TRUE (back.verification.up_axis.has_value ());
  EXPECT_NEAR ((*back.verification.up_axis - Eigen::Vector3d::UnitZ ()).norm (), 0.0, 1e-12);
  EXPECT_NEAR (back.verification.max_up_angle, m.verification.max_up_angle, 1e-12);
  for (const auto &bad : std::vector<std::pair<json, std::string>> {{-1, "[0, 180]"}, {181, "[0, 180]"}, {"flat", "number"}})
  {
    j["verification"]["max_up_angle_deg"] = bad.first;
    expectJsonError (j, "verification.max_up_angle_deg", bad.second);
  }
  j["verification"]["max_up_angle_deg"] = 20;
  j["verification"]["up_axis"] = {0, 0, 0};
  expectJsonError (j, "verification.up_axis", "zero");
  j["verification"]["up_axis"] = {0, 1};
  expectJsonError (j, "verification.up_axis", "3");
  j["verification"].erase ("up_axis");
  expectJsonError (j, "verification.max_up_angle_deg", "needs verification.up_axis");
}

TEST (ObjectModelValidation, OtherVerificationValues)
{
  json j = baseJson ();
  j["verification"]["max_fit_error"] = 0;
  expectJsonError (j, "verification.max_fit_error", "positive");
  j = baseJson ();
  j["verification"]["max_rigid_angle_deg"] = 270;
  expectJsonError (j, "verification.max_rigid_angle_deg", "[0, 180]");
  j = baseJson ();
  j["verification"] = json::array ();
  expectJsonError (j, "verification", "object");
}

TEST (ObjectModelValidation, NonFiniteNumbers)
{
  // JSON has no NaN/Infinity literals; out-of-range numbers overflow and are rejected.
  std::string text = baseJson ().dump ();
  const std::string from = "\"a\":[10,8,20]";
  const auto pos = text.find (from);
  ASSERT_NE (pos, std::string::npos) << text;
  text.replace (pos, from.size (), "\"a\":[1e400,8,20]");
  expectError (text, "not valid JSON at line 1, column ", "1e400");
  expectError ("{\n  \"version\": 1,\n  \"x\": -2e999\n}", "at line 3, column 8", "finite");
  expectError (R"({"format": NaN})", "not valid JSON");
  expectError (R"({"format": Infinity})", "not valid JSON");
  expectError ("-1e400", "not valid JSON");
}

TEST (ObjectModelValidation, NotJsonReportsPosition)
{
  expectError ("{\"format\": \"pcl_superquadric.object_model\",\n \"version\": 1,,}", "not valid JSON", "line 2");
  expectError ("{\"format\": \"pcl_superquadric.object_model\", \"version\": 1,,}", "at byte ");
  expectError ("{\"format\": \"pcl_superquadric.object_model\"", "not valid JSON");
}

TEST (ObjectModelValidation, DegenerateDocuments)
{
  expectError ("", "not valid JSON");
  expectError ("   \n", "not valid JSON");
  expectError ("null", "(top level)", "object");
  expectError ("[]", "(top level)", "object");
  expectError ("[1, 2, {\"a\": 3}]", "(top level)", "object");
  expectError ("42", "(top level)", "object");
  expectError ("\"text\"", "(top level)", "object");
  expectError ("{}", "format", "missing");
  expectError (std::string ("\x00\xff\xfe garbage", 11), "not valid JSON");
  expectError ("{\"format\": \"\xff\xfe\"}", "not valid JSON");
}

TEST (ObjectModelValidation, DeeplyNestedGarbage)
{
  const int depth = 100000;
  expectError (std::string (depth, '['), "not valid JSON");
  expectError (std::string (depth, '[') + std::string (depth, ']'), "(top level)", "object");
  std::string nested_object;
  for (int i = 0; i < depth; ++i)
    nested_object += "{\"a\":";
  expectError (nested_object + "1" + std::string (depth, '}'), "a", "unknown key");
  json j = baseJson ();
  json deep = 1;
  for (int i = 0; i < 1000; ++i)
    deep = json::array ({deep});
  j["parts"][0]["a"] = deep;
  expectJsonError (j, "parts[0].a", "3");
  j = baseJson ();
  j["constraints"]["body"]["volume"] = deep;
  expectJsonError (j, "constraints.body.volume", "interval");
}

TEST (ObjectModelValidation, RandomMutationsNeverThrow)
{
  const std::string text = baseJson ().dump ();
  std::mt19937 rng (1234);
  std::uniform_int_distribution<std::size_t> pos (0, text.size () - 1);
  std::uniform_int_distribution<int> byte (0, 255);
  int failures = 0;
  for (int trial = 0; trial < 2000; ++trial)
  {
    std::string mutated = text;
    for (int k = 0; k < 3; ++k)
      mutated[pos (rng)] = static_cast<char> (byte (rng));
    ObjectModel m;
    std::string error;
    bool ok = false;
    EXPECT_NO_THROW (ok = parseObjectModel (mutated, m, error));
    if (!ok)
    {
      ++failures;
      EXPECT_FALSE (error.empty ());
    }
    else
    {
      EXPECT_NO_THROW (forwardKinematics (m, Eigen::Isometry3d::Identity ()));
    }
  }
  EXPECT_GT (failures, 0);
}

TEST (ObjectModelLoad, FileNotFound)
{
  ObjectModel m;
  std::string error;
  EXPECT_FALSE (loadObjectModel ("/nonexistent/dir/model.json", m, error));
  EXPECT_NE (error.find ("/nonexistent/dir/model.json"), std::string::npos) << error;
  EXPECT_NE (error.find ("cannot open"), std::string::npos) << error;
}

TEST (ObjectModelLoad, DirectoryIsNotAModel)
{
  ObjectModel m;
  std::string error;
  EXPECT_FALSE (loadObjectModel (sourceDir () + "/data/models", m, error));
  EXPECT_NE (error.find ("directory"), std::string::npos) << error;
}

TEST (ObjectModelLoad, ErrorsCarryTheFilePath)
{
  const std::string path = ::testing::TempDir () + "/pcl_sq_bad_model.json";
  {
    std::ofstream out (path);
    json j = baseJson ();
    j["joints"][1]["child"] = "hand";
    out << j.dump (2);
  }
  ObjectModel m;
  std::string error;
  EXPECT_FALSE (loadObjectModel (path, m, error));
  EXPECT_NE (error.find (path), std::string::npos) << error;
  EXPECT_NE (error.find ("joints[1].child: unknown part 'hand'"), std::string::npos) << error;
  std::remove (path.c_str ());
}
