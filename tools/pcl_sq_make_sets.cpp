/*
 * pcl_sq_make_sets: regenerate the benchmark sets (stand-ins for the paper's range images) deterministically
 * from seeds: for every scan a scene file, the organized range image with ground-truth labels, the ground-truth
 * superquadrics and a JSON sidecar, plus an index of the whole set.
 *
 * Sets (Krivic & Solina 2004, Sections 3-4):
 *   isolated   the figurine in 7 poses x 8 viewpoints = 56 scans, alone on the table
 *   complex    20 scenes with one or two figurines among 20-60 other parts on the table
 *   negatives  10 scenes of clutter, no figurine (any figurine found there is a false positive)
 *   simple     the H-object among a few other blocks and cylinders (Fig. 5), 4 viewpoints
 * With -sensor kinect (metre scale, Kinect-like depth noise):
 *   tabletop   12 scenes of 2-6 boxes, cylinders, spheres and superquadrics (3-12 cm) on a table seen from 1-1.8 m
 *   people_learn  40 scenes of 1-3 people (data/models/human.json: standing, walking, gesturing) on a floor
 *   people     20 scenes of 1-5 people among furniture-like boxes and poles, with X.people.json: which people are
 *              fully visible
 */
#include "option_table.h"
#include "tool_common.h"

#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/common/object_model.h>
#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/simulation/scene_description.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include <pcl/console/print.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

using namespace pcl::console;
namespace sq = pcl::superquadric;
namespace fs = std::filesystem;
using nlohmann::json;

namespace
{
const char *const kTool = "pcl_sq_make_sets";

/** The seven figurine configurations: child part -> ZYZ joint angles in degrees. */
std::vector<std::pair<std::string, json>>
figurinePoses ()
{
  return {
      {"neutral", json::object ()},
      {"arms_out", {{"upper_arm_1", {180, 70, 0}}, {"upper_arm_2", {0, 70, 0}}}},
      {"walking",
       {{"thigh_1", {90, 25, 0}}, {"thigh_2", {-90, 25, 0}}, {"shank_1", {90, -20, 0}},
        {"upper_arm_1", {-90, 25, 0}}, {"upper_arm_2", {90, 25, 0}}, {"forearm_1", {90, 20, 0}}}},
      {"waving", {{"upper_arm_1", {180, 150, 0}}, {"forearm_1", {180, 30, 0}}, {"head", {40, 0, 0}}}},
      {"arms_forward", {{"upper_arm_1", {90, 80, 0}}, {"upper_arm_2", {90, 80, 0}}, {"head", {0, 15, 0}}}},
      {"squatting",
       {{"thigh_1", {90, 80, 0}}, {"thigh_2", {90, 80, 0}}, {"shank_1", {90, -80, 0}}, {"shank_2", {90, -80, 0}},
        {"upper_arm_1", {90, 40, 0}}, {"upper_arm_2", {90, 40, 0}}}},
      {"reaching",
       {{"upper_arm_2", {0, 120, 0}}, {"forearm_2", {90, 40, 0}}, {"thigh_1", {180, 20, 0}},
        {"head", {-30, 10, 0}}}},
  };
}

/** Height of the object's lowest surface point above its central part's centre (negative: below). */
double
lowestPoint (const sq::ObjectModel &model, const json &angles_deg)
{
  sq::JointAngles angles;
  for (auto it = angles_deg.begin (); it != angles_deg.end (); ++it)
    angles[it.key ()] = Eigen::Vector3d (it.value ()[0], it.value ()[1], it.value ()[2]) * M_PI / 180.0;
  double lowest = 0.0;
  for (const sq::Superquadric &part : sq::forwardKinematics (model, Eigen::Isometry3d::Identity (), angles))
    for (int i = 0; i <= 32; ++i)
      for (int j = 0; j < 64; ++j)
        lowest = std::min (lowest, part.surfacePoint (-M_PI / 2 + M_PI * i / 32, -M_PI + 2 * M_PI * j / 64).z ());
  return lowest;
}

json
vec (const Eigen::Vector3d &v)
{
  return json::array ({v.x (), v.y (), v.z ()});
}

/** Sensor on a circle around the work space: azimuth and elevation in degrees, about 60 cm away. */
json
sensorAt (double azimuth_deg, double elevation_deg)
{
  const double az = azimuth_deg * M_PI / 180.0, el = elevation_deg * M_PI / 180.0;
  const Eigen::Vector3d look_at (0.0, 0.0, 40.0);
  const Eigen::Vector3d position = look_at + 600.0 * Eigen::Vector3d (std::cos (el) * std::sin (az),
                                                                      -std::cos (el) * std::cos (az), std::sin (el));
  return {{"width", 450}, {"height", 450}, {"position", vec (position)}, {"look_at", vec (look_at)},
          {"up", {0, 0, 1}}, {"fov_deg", 30}};
}

/** A scene skeleton: the table, noise, projector shadows (projector 12 cm to the sensor's right). */
json
sceneSkeleton (const json &sensor, const std::string &realism, std::uint64_t seed)
{
  const Eigen::Vector3d position (sensor["position"][0], sensor["position"][1], sensor["position"][2]);
  const Eigen::Vector3d look_at (sensor["look_at"][0], sensor["look_at"][1], sensor["look_at"][2]);
  const Eigen::Vector3d right = (look_at - position).cross (Eigen::Vector3d::UnitZ ()).normalized ();
  return {{"format", "pcl_superquadric.scene"},
          {"version", 1},
          {"units", "mm"},
          {"objects", json::array ()},
          {"superquadrics", json::array ()},
          {"boxes", json::array ()},
          {"planes", {{{"point", {0, 0, 0}}, {"normal", {0, 0, 1}}}}},
          {"sensor", sensor},
          {"noise", {{"range_sigma", 0.2}}},
          {"shadows", {{"projector_offset", vec (120.0 * right)}}},
          {"realism", {{"level", realism}}},
          {"seed", seed}};
}

/** The skeleton of a metre-scale scene seen by the Kinect-like sensor (its own noise and shadows): a floor or table
  * plane z = 0, nothing on it. */
json
kinectScene (const Eigen::Vector3d &position, const Eigen::Vector3d &look_at, const std::string &realism, std::uint64_t seed)
{
  return {{"format", "pcl_superquadric.scene"},
          {"version", 1},
          {"units", "m"},
          {"objects", json::array ()},
          {"superquadrics", json::array ()},
          {"boxes", json::array ()},
          {"planes", {{{"point", {0, 0, 0}}, {"normal", {0, 0, 1}}}}},
          {"sensor", {{"model", "kinect"}, {"position", vec (position)}, {"look_at", vec (look_at)}, {"up", {0, 0, 1}}}},
          {"realism", {{"level", realism}}},
          {"seed", seed}};
}

/** Footprints already on the table, for placing things without overlap. */
struct Table
{
  std::vector<std::pair<Eigen::Vector2d, double>> taken;
  double half_width {110.0};
  /** Free gap between footprints. */
  double margin {2.0};

  bool
  place (std::mt19937 &rng, double radius, Eigen::Vector2d &at, int tries = 200)
  {
    std::uniform_real_distribution<double> u (-half_width + radius, half_width - radius);
    for (int k = 0; k < tries; ++k)
    {
      const Eigen::Vector2d c (u (rng), u (rng));
      bool free = true;
      for (const auto &t : taken)
        free = free && (c - t.first).norm () > radius + t.second + margin;
      if (free)
      {
        taken.emplace_back (c, radius);
        at = c;
        return true;
      }
    }
    return false;
  }
};

/** The mix and sizes of random primitives standing (or lying) on a table. */
struct PrimitiveMix
{
  /** A draw kind in [0, 1) below box_below is a box, then a cylinder, then a ball; the rest random superquadrics. */
  double box_below, cylinder_below, ball_below;
  /** Ranges (lo, hi) of: the box's half extents in x and y, and in z. */
  double box_xy[2], box_z[2];
  /** The cylinder's radius, half height, and the probability that it lies on its side. */
  double cylinder_radius[2], cylinder_half_height[2], lying_probability;
  double ball_radius[2];
  /** The random superquadric's a1 and a2, a3, and e1 and e2. */
  double other_a12[2], other_a3[2], other_e[2];
};

/** Clutter of the figurine sets (mm). */
const PrimitiveMix kClutterMix {0.4, 0.65, 0.8, {4, 16}, {3, 14}, {3, 10}, {6, 22}, 0.5, {4, 14}, {4, 14}, {4, 16}, {0.1, 1.9}};
/** Objects of the Kinect tabletop set (m): cans, bottles, balls, boxes. */
const PrimitiveMix kTabletopMix {0.4, 0.75, 0.85, {0.03, 0.12}, {0.03, 0.12}, {0.03, 0.06}, {0.05, 0.12}, 0.3,
                                 {0.04, 0.08}, {0.03, 0.08}, {0.03, 0.08}, {0.2, 1.5}};

/** Draws one primitive of \a mix for the draw \a kind and puts it on the table; false when it does not fit. */
bool
addPrimitive (json &scene, Table &table, std::mt19937 &rng, double kind, double yaw, const PrimitiveMix &mix)
{
  std::uniform_real_distribution<double> unit (0.0, 1.0);
  auto range = [&] (const double (&r)[2]) { return r[0] + (r[1] - r[0]) * unit (rng); };
  Eigen::Vector2d at;
  if (kind < mix.box_below)
  {
    const Eigen::Vector3d half (range (mix.box_xy), range (mix.box_xy), range (mix.box_z));
    if (!table.place (rng, half.head<2> ().norm (), at))
      return false;
    scene["boxes"].push_back ({{"size", vec (half)}, {"t", {at.x (), at.y (), half.z ()}}, {"euler_zyz_deg", {yaw, 0, 0}}});
    return true;
  }
  double a1, a2, a3, e1, e2, tilt = 0.0;
  if (kind < mix.cylinder_below)
  {
    a1 = a2 = range (mix.cylinder_radius);
    a3 = range (mix.cylinder_half_height);
    e1 = 0.1;
    e2 = 1.0;
    tilt = unit (rng) < mix.lying_probability ? 90.0 : 0.0;
  }
  else if (kind < mix.ball_below)
  {
    a1 = a2 = a3 = range (mix.ball_radius);
    e1 = e2 = 1.0;
  }
  else
  {
    a1 = range (mix.other_a12);
    a2 = range (mix.other_a12);
    a3 = range (mix.other_a3);
    e1 = range (mix.other_e);
    e2 = range (mix.other_e);
  }
  const double radius = tilt > 0.0 ? std::max (a3, a1) : std::max (a1, a2) * 1.42;
  const double height = tilt > 0.0 ? a1 : a3;
  if (!table.place (rng, radius, at))
    return false;
  scene["superquadrics"].push_back ({{"a", {a1, a2, a3}}, {"e", {e1, e2}}, {"t", {at.x (), at.y (), height}},
                                     {"euler_zyz_deg", {yaw, tilt, 0}}});
  return true;
}

/** Adds 1..n clutter items (boxes, cylinders, spheres, random superquadrics, H-objects) until \a parts parts. */
int
addClutter (json &scene, Table &table, std::mt19937 &rng, int parts, const std::string &h_model)
{
  std::uniform_real_distribution<double> unit (0.0, 1.0);
  auto range = [&] (double lo, double hi) { return lo + (hi - lo) * unit (rng); };
  int added = 0;
  int failures = 0;
  while (added < parts && failures < 50)
  {
    const double kind = unit (rng);
    const double yaw = range (-180.0, 180.0);
    Eigen::Vector2d at;
    if (kind < 0.1 && parts - added >= 3)
    {
      // Articulated clutter: an H-object (3 parts) standing on the table.
      if (!table.place (rng, 40.0, at))
      {
        ++failures;
        continue;
      }
      scene["objects"].push_back ({{"model", h_model}, {"pose", {{"t", {at.x (), at.y (), 30.0}}, {"euler_zyz_deg", {yaw, 0, 0}}}}});
      added += 3;
      continue;
    }
    if (!addPrimitive (scene, table, rng, kind, yaw, kClutterMix))
    {
      ++failures;
      continue;
    }
    ++added;
  }
  return added;
}

struct Generator
{
  std::string out_dir;
  std::string models_dir;
  std::string realism;
  std::uint64_t seed;
  int threads;
  int max_scenes {-1};
  sq::ObjectModel figurine;
  sq::ObjectModel human;

  /** Writes scene.json, scan .pcd, ground truth .gt.pcd and .gt.json; appends to the set's index. */
  bool
  emit (const std::string &set, const std::string &name, const json &scene, json &index, std::string &error)
  {
    const fs::path dir = fs::path (out_dir) / set;
    const fs::path scene_path = dir / (name + ".scene.json");
    // Model paths relative to the scene file, so a set can be moved as a whole.
    json portable = scene;
    for (auto &object : portable["objects"])
      object["model"] = fs::relative (fs::path (object["model"].get<std::string> ()), fs::absolute (dir)).string ();
    if (!sq::writeFileAtomically (scene_path.string (), [&] (const std::string &tmp) {
          std::ofstream out (tmp);
          out << portable.dump (2) << "\n";
          return static_cast<bool> (out);
        }, error))
      return false;
    sq::SceneDescription description;
    if (!sq::loadSceneDescription (scene_path.string (), description, error))
      return false;
    sq::ScanResult result;
    if (!sq::renderScene (description, result, error, threads))
      return false;
    if (!sq::savePCDFileAtomic ((dir / (name + ".pcd")).string (), result.cloud, error) ||
        !sq::saveSuperquadricPCD ((dir / (name + ".gt.pcd")).string (), result.parts, error))
      return false;
    const std::string gt = sq::groundTruthToJson (description, result);
    if (!sq::writeFileAtomically ((dir / (name + ".gt.json")).string (), [&] (const std::string &tmp) {
          std::ofstream out (tmp);
          out << gt << "\n";
          return static_cast<bool> (out);
        }, error))
      return false;
    int figurines = 0;
    for (const auto &object : description.objects)
      figurines += object.model.name == "figurine";
    std::size_t hits = 0;
    for (const auto &p : result.cloud)
      hits += std::isfinite (p.x);
    index["scans"].push_back ({{"name", name}, {"scan", name + ".pcd"}, {"figurines", figurines},
                               {"objects", description.objects.size ()},
                               {"parts", result.parts.size ()}, {"valid_pixels", hits}});
    print_info ("  %s/%s: %zu parts, %d figurine(s), %zu valid pixels\n", set.c_str (), name.c_str (),
                result.parts.size (), figurines, hits);
    return true;
  }

  json
  figurineObject (const std::string &pose_name, const json &angles, const Eigen::Vector2d &at, double yaw) const
  {
    (void) pose_name;
    const double lift = -lowestPoint (figurine, angles);
    return {{"model", (fs::path (models_dir) / "figurine.json").string ()},
            {"pose", {{"t", {at.x (), at.y (), lift}}, {"euler_zyz_deg", {yaw, 0, 0}}}},
            {"joint_angles_deg", angles}};
  }

  bool
  isolated (std::string &error)
  {
    json index = {{"set", "isolated"}, {"scans", json::array ()}};
    std::mt19937 rng (static_cast<std::uint32_t> (seed * 31 + 1));
    std::uniform_real_distribution<double> yaw (-180.0, 180.0);
    const auto poses = figurinePoses ();
    for (std::size_t p = 0; p < poses.size (); ++p)
    {
      const double object_yaw = yaw (rng);
      for (int v = 0; v < 8; ++v)
      {
        json scene = sceneSkeleton (sensorAt (45.0 * v, 40.0), realism, seed + 100 * p + v);
        scene["objects"].push_back (figurineObject (poses[p].first, poses[p].second, Eigen::Vector2d::Zero (), object_yaw));
        const std::string name = "pose" + std::to_string (p + 1) + "_" + poses[p].first + "_view" + std::to_string (v + 1);
        if (!emit ("isolated", name, scene, index, error))
          return false;
      }
    }
    return writeIndex ("isolated", index, error);
  }

  bool
  cluttered (const std::string &set, int count, bool with_figurines, std::string &error)
  {
    json index = {{"set", set}, {"scans", json::array ()}};
    std::mt19937 rng (static_cast<std::uint32_t> (seed * 31 + (with_figurines ? 2 : 3)));
    std::uniform_real_distribution<double> unit (0.0, 1.0);
    const auto poses = figurinePoses ();
    for (int s = 0; s < count; ++s)
    {
      json scene = sceneSkeleton (sensorAt (360.0 * unit (rng), 35.0 + 20.0 * unit (rng)), realism,
                                  seed + 1000 * (with_figurines ? 1 : 2) + s);
      Table table;
      int figurines = 0;
      if (with_figurines)
      {
        const int wanted = 1 + s % 2;
        for (int f = 0; f < wanted; ++f)
        {
          Eigen::Vector2d at;
          if (!table.place (rng, 40.0, at))
            continue;
          const auto &pose = poses[static_cast<std::size_t> (unit (rng) * poses.size ()) % poses.size ()];
          scene["objects"].push_back (figurineObject (pose.first, pose.second, at, 360.0 * unit (rng) - 180.0));
          ++figurines;
        }
      }
      // 20-60 other parts (a figurine has 10); the table may hold fewer when it is full.
      const int clutter = 20 + std::min (40, static_cast<int> (unit (rng) * 41.0));
      addClutter (scene, table, rng, clutter, (fs::path (models_dir) / "h_object.json").string ());
      char name[32];
      std::snprintf (name, sizeof (name), "scene%02d", s + 1);
      if (!emit (set, name, scene, index, error))
        return false;
    }
    return writeIndex (set, index, error);
  }

  bool
  simple (std::string &error)
  {
    json index = {{"set", "simple"}, {"scans", json::array ()}};
    std::mt19937 rng (static_cast<std::uint32_t> (seed * 31 + 4));
    for (int v = 0; v < 4; ++v)
    {
      json scene = sceneSkeleton (sensorAt (30.0 + 90.0 * v, 45.0), "ideal", seed + 3000 + v);
      scene["objects"].push_back ({{"model", (fs::path (models_dir) / "h_object.json").string ()},
                                   {"pose", {{"t", {0, 0, 30}}, {"euler_zyz_deg", {20, 0, 0}}}}});
      // A few blocks and cylinders around it, as in Fig. 5.
      scene["boxes"].push_back ({{"size", {14, 9, 6}}, {"t", {-60, 35, 6}}, {"euler_zyz_deg", {30, 0, 0}}});
      scene["boxes"].push_back ({{"size", {8, 8, 12}}, {"t", {55, -45, 12}}, {"euler_zyz_deg", {-15, 0, 0}}});
      scene["superquadrics"].push_back ({{"a", {7, 7, 16}}, {"e", {0.1, 1.0}}, {"t", {60, 40, 16}}, {"euler_zyz_deg", {0, 0, 0}}});
      scene["superquadrics"].push_back ({{"a", {6, 6, 18}}, {"e", {0.1, 1.0}}, {"t", {-50, -50, 6}}, {"euler_zyz_deg", {60, 90, 0}}});
      const std::string name = "h_object_view" + std::to_string (v + 1);
      if (!emit ("simple", name, scene, index, error))
        return false;
    }
    (void) rng;
    return writeIndex ("simple", index, error);
  }

  /** Kinect scale (metres): primitives the size of household objects on a table seen from 1-1.8 m. */
  bool
  tabletop (std::string &error)
  {
    json index = {{"set", "tabletop"}, {"scans", json::array ()}};
    std::mt19937 rng (static_cast<std::uint32_t> (seed * 31 + 5));
    std::uniform_real_distribution<double> unit (0.0, 1.0);
    auto range = [&] (double lo, double hi) { return lo + (hi - lo) * unit (rng); };
    for (int s = 0; s < 12; ++s)
    {
      const double az = range (0.0, 2.0 * M_PI), el = range (35.0, 60.0) * M_PI / 180.0, dist = range (1.0, 1.8);
      const Eigen::Vector3d look_at (0.0, 0.0, 0.05);
      const Eigen::Vector3d position = look_at + dist * Eigen::Vector3d (std::cos (el) * std::sin (az),
                                                                         -std::cos (el) * std::cos (az), std::sin (el));
      json scene = kinectScene (position, look_at, realism, seed + 4000 + s);
      Table table;
      table.half_width = 0.3;
      table.margin = 0.03;
      const int wanted = 2 + static_cast<int> (unit (rng) * 5.0) % 5;
      for (int o = 0, failures = 0; o < wanted && failures < 50;)
      {
        const double kind = unit (rng);
        const double yaw = range (-180.0, 180.0);
        if (!addPrimitive (scene, table, rng, kind, yaw, kTabletopMix))
        {
          ++failures;
          continue;
        }
        ++o;
      }
      char name[32];
      std::snprintf (name, sizeof (name), "scene%02d", s + 1);
      if (!emit ("tabletop", name, scene, index, error))
        return false;
    }
    return writeIndex ("tabletop", index, error);
  }

  /** Ground-truth visibility of the people of a scan: for each person, its part pixels in the scan against the
    * pixels it would have alone (the other people moved out of sight, clutter removed) in an image twice as
    * wide and high at the same focal length with no depth limit, so that leaving the frame, the 4 m depth limit
    * and occlusion all count. Fully visible: every part with at least kMinExpected pixels alone keeps at least
    * kMinVisibleFraction of them. */
  bool
  peopleVisibility (const fs::path &dir, const std::string &name, const json &scene,
                    const std::vector<std::string> &pose_names, json &people, std::string &error)
  {
    const double kMinVisibleFraction = 0.8;
    const unsigned kMinExpected = 30;
    sq::SceneDescription description;
    if (!sq::loadSceneDescription ((dir / (name + ".scene.json")).string (), description, error))
      return false;
    sq::ScanResult scan;
    if (!sq::renderScene (description, scan, error, threads))
      return false;
    std::map<std::uint32_t, unsigned> seen;
    for (const auto &part : scan.parts)
      seen[part.label] = part.support;
    people = json::array ();
    for (std::size_t o = 0; o < scene["objects"].size (); ++o)
    {
      json alone = scene;
      alone["boxes"] = json::array ();
      alone["superquadrics"] = json::array ();
      for (std::size_t k = 0; k < alone["objects"].size (); ++k)
        if (k != o)
          alone["objects"][k]["pose"]["t"] = {0.0, -1000.0, 0.0}; // far behind the sensor: same labels, out of sight
      alone["sensor"]["width"] = 1280;
      alone["sensor"]["height"] = 960;
      alone["sensor"]["fov_deg"] = 2.0 * std::atan (640.0 / 580.0) * 180.0 / M_PI;
      alone["sensor"]["kinect"] = {{"max_depth", 1000.0}, {"min_depth", 0.01}};
      alone["sensor"]["max_range"] = 1000.0;
      sq::SceneDescription wide;
      if (!sq::parseSceneDescription (alone.dump (), dir.string (), wide, error))
        return false;
      sq::ScanResult expected;
      if (!sq::renderScene (wide, expected, error, threads))
        return false;
      json parts = json::array ();
      bool fully = true;
      unsigned total_expected = 0, total_seen = 0;
      for (std::size_t p = 0; p < human.parts.size (); ++p)
      {
        const std::uint32_t label = static_cast<std::uint32_t> (100 * o + p + 1);
        unsigned exp = 0;
        for (const auto &part : expected.parts)
          if (part.label == label)
            exp = part.support;
        const unsigned vis = seen.count (label) ? seen[label] : 0u;
        total_expected += exp;
        total_seen += std::min (vis, exp);
        if (exp >= kMinExpected && vis < kMinVisibleFraction * exp)
          fully = false;
        parts.push_back ({{"name", human.parts[p].name}, {"label", label}, {"expected_pixels", exp},
                          {"visible_pixels", vis}});
      }
      const json &obj = scene["objects"][o];
      people.push_back ({{"object", o}, {"pose", o < pose_names.size () ? pose_names[o] : ""}, {"t", obj["pose"]["t"]},
                         {"fully_visible", fully}, {"expected_pixels", total_expected},
                         {"visible_pixels", total_seen}, {"parts", parts}});
    }
    return true;
  }

  /** Joint angles (degrees, ZYZ) tilting a limb away from its parent's main axis by theta towards the horizontal
    * direction alpha (degrees, parent frame; 0 = +x, -90 = -y = the person's front) with no roll: the limb's
    * body, which hangs from its joint along -z, then points towards alpha. */
  static json
  tilt (double alpha_deg, double theta_deg)
  {
    const double phi = std::remainder (alpha_deg + 180.0, 360.0);
    return {phi, theta_deg, -phi};
  }

  /** A random standing, walking or gesturing pose within the model's joint limits; family in [0, 3). */
  static json
  humanPose (std::mt19937 &rng, int family, std::string &pose_name)
  {
    std::uniform_real_distribution<double> unit (0.0, 1.0);
    auto range = [&] (double lo, double hi) { return lo + (hi - lo) * unit (rng); };
    const double front = -90.0, back = 90.0, out_1 = 0.0, out_2 = 180.0;
    json a = json::object ();
    a["head"] = tilt (range (-180.0, 180.0), range (0.0, 15.0));
    // Standing: arms hanging a little away from the body, elbows and knees nearly straight.
    a["upper_arm_1"] = tilt (out_1 + range (-40.0, 40.0), range (3.0, 15.0));
    a["upper_arm_2"] = tilt (out_2 + range (-40.0, 40.0), range (3.0, 15.0));
    a["forearm_1"] = tilt (front, range (0.0, 25.0));
    a["forearm_2"] = tilt (front, range (0.0, 25.0));
    a["thigh_1"] = tilt (out_1 + range (-60.0, 60.0), range (0.0, 8.0));
    a["thigh_2"] = tilt (out_2 + range (-60.0, 60.0), range (0.0, 8.0));
    a["shank_1"] = tilt (back, range (0.0, 6.0));
    a["shank_2"] = tilt (back, range (0.0, 6.0));
    if (family == 0)
      pose_name = "standing";
    else if (family == 1)
    {
      // Walking: one thigh forward, the other back, the swing knee bent, arms swinging against the legs.
      pose_name = "walking";
      const double stride = range (0.4, 1.0);
      const bool first_forward = unit (rng) < 0.5;
      const std::string fwd = first_forward ? "1" : "2", bwd = first_forward ? "2" : "1";
      a["thigh_" + fwd] = tilt (front, 30.0 * stride);
      a["thigh_" + bwd] = tilt (back, 15.0 * stride);
      a["shank_" + fwd] = tilt (back, range (5.0, 20.0));
      a["shank_" + bwd] = tilt (back, range (10.0, 60.0) * stride);
      a["upper_arm_" + fwd] = tilt (back, range (10.0, 30.0) * stride);
      a["upper_arm_" + bwd] = tilt (front, range (10.0, 30.0) * stride);
      a["forearm_" + fwd] = tilt (front, range (5.0, 25.0));
      a["forearm_" + bwd] = tilt (front, range (15.0, 50.0));
    }
    else
    {
      // Gesturing: one arm (or both) raised forwards or sideways, elbow bent (pointing, waving, reaching).
      pose_name = "gesturing";
      const int arms = unit (rng) < 0.3 ? 2 : 1;
      const bool first = unit (rng) < 0.5;
      for (int k = 0; k < arms; ++k)
      {
        const std::string s = (first != (k == 1)) ? "1" : "2";
        const double side = s == "1" ? out_1 : out_2;
        const double direction = front + (side - front) * range (0.0, 1.0); // between front and its side
        a["upper_arm_" + s] = tilt (direction, range (50.0, 160.0));
        a["forearm_" + s] = tilt (front, range (0.0, 110.0));
      }
    }
    return a;
  }

  /** Kinect scale (metres): people standing, walking and gesturing on a floor, 2.4-3.8 m from a sensor at
    * 1.0-1.6 m height; with clutter, furniture-like boxes and poles at 1.5-4 m. */
  bool
  people (const std::string &set, int count, bool clutter, std::string &error)
  {
    json index = {{"set", set}, {"scans", json::array ()}};
    std::mt19937 rng (static_cast<std::uint32_t> (seed * 31 + (clutter ? 7 : 6)));
    std::uniform_real_distribution<double> unit (0.0, 1.0);
    auto range = [&] (double lo, double hi) { return lo + (hi - lo) * unit (rng); };
    const fs::path dir = fs::path (out_dir) / set;
    if (max_scenes >= 0)
      count = std::min (count, max_scenes);
    for (int s = 0; s < count; ++s)
    {
      const double height = range (1.0, 1.6);
      const Eigen::Vector3d position (0.0, 0.0, height);
      const Eigen::Vector3d look_at (0.0, 3.0, range (0.8, 1.0));
      json scene = kinectScene (position, look_at, realism, seed + (clutter ? 6000 : 5000) + s);
      // Footprints on the floor (centre, radius), sampled by distance and bearing from the sensor.
      std::vector<std::pair<Eigen::Vector2d, double>> taken;
      std::vector<std::string> pose_names;
      auto place = [&] (double dmin, double dmax, double bearing, double radius, Eigen::Vector2d &at) {
        for (int k = 0; k < 200; ++k)
        {
          const double d = range (dmin, dmax), b = range (-bearing, bearing) * M_PI / 180.0;
          const Eigen::Vector2d c (d * std::sin (b), d * std::cos (b));
          bool free = true;
          for (const auto &t : taken)
            free = free && (c - t.first).norm () > radius + t.second + 0.05;
          if (free)
          {
            taken.emplace_back (c, radius);
            at = c;
            return true;
          }
        }
        return false;
      };
      const int wanted = clutter ? 1 + s % 5 : 1 + static_cast<int> (unit (rng) * 3.0) % 3;
      for (int k = 0; k < wanted; ++k)
      {
        Eigen::Vector2d at;
        if (!place (2.4, 3.8, 22.0, 0.35, at))
          continue;
        std::string pose_name;
        const json angles = humanPose (rng, static_cast<int> (unit (rng) * 3.0) % 3, pose_name);
        // Heading: with b = atan2 (-x, -y) (180 deg straight ahead), yaw = 180 - b turns the front (-y) to the
        // sensor; yaw = b + 180 does so only straight ahead, so the heading relative to facing the sensor is twice
        // the person's bearing from the optical axis (at most 22 deg) plus U(-100, 100) deg. Kept as it is: the
        // sets are defined by this formula.
        const double b = std::atan2 (-at.x (), -at.y ()) * 180.0 / M_PI;
        const double yaw = b + 180.0 + range (-100.0, 100.0);
        const double lift = 0.068 - lowestPoint (human, angles); // the ankles (no feet) 0.039 H above the floor
        scene["objects"].push_back ({{"model", (fs::path (models_dir) / "human.json").string ()},
                                     {"pose", {{"t", {at.x (), at.y (), lift}},
                                               {"euler_zyz_deg", {std::remainder (yaw, 360.0), 0, 0}}}},
                                     {"joint_angles_deg", angles}});
        pose_names.push_back (pose_name);
      }
      if (clutter)
      {
        const int items = 2 + static_cast<int> (unit (rng) * 5.0) % 5;
        for (int k = 0, failures = 0; k < items && failures < 50;)
        {
          const double kind = unit (rng), yaw = range (-180.0, 180.0);
          Eigen::Vector2d at;
          if (kind < 0.6) // furniture-like box: a table, a cabinet, a chair-sized block, a low bench
          {
            const Eigen::Vector3d half (range (0.2, 0.6), range (0.2, 0.45), range (0.2, 0.6));
            if (!place (1.5, 4.0, 26.0, half.head<2> ().norm (), at))
            {
              ++failures;
              continue;
            }
            scene["boxes"].push_back ({{"size", vec (half)}, {"t", {at.x (), at.y (), half.z ()}},
                                       {"euler_zyz_deg", {yaw, 0, 0}}});
          }
          else // pole: a thin standing cylinder (a lamp, a coat stand)
          {
            const double r = range (0.015, 0.05), h = range (0.5, 1.0);
            if (!place (1.5, 4.0, 26.0, 0.1, at))
            {
              ++failures;
              continue;
            }
            scene["superquadrics"].push_back ({{"a", {r, r, h}}, {"e", {0.1, 1.0}}, {"t", {at.x (), at.y (), h}},
                                               {"euler_zyz_deg", {yaw, 0, 0}}});
          }
          ++k;
        }
      }
      char name[32];
      std::snprintf (name, sizeof (name), "scene%02d", s + 1);
      if (!emit (set, name, scene, index, error))
        return false;
      if (!clutter)
        continue; // the learning set needs no visibility ground truth
      json people_truth;
      if (!peopleVisibility (dir, name, scene, pose_names, people_truth, error))
        return false;
      int fully = 0;
      for (const auto &p : people_truth)
        fully += p["fully_visible"].get<bool> ();
      index["scans"].back ()["people"] = people_truth.size ();
      index["scans"].back ()["fully_visible_people"] = fully;
      if (!sq::writeFileAtomically ((dir / (std::string (name) + ".people.json")).string (), [&] (const std::string &tmp) {
            std::ofstream out (tmp);
            out << json ({{"format", "pcl_superquadric.people_ground_truth"}, {"version", 1},
                          {"fully_visible_rule", "every part with >= 30 pixels when the person is alone in a "
                                                 "2x wider and higher image (same focal, no depth limit) keeps "
                                                 ">= 80% of them in the scan"},
                          {"people", people_truth}}).dump (2)
                << "\n";
            return static_cast<bool> (out);
          }, error))
        return false;
      print_info ("    %zu people, %d fully visible\n", people_truth.size (), fully);
    }
    return writeIndex (set, index, error);
  }

  bool
  writeIndex (const std::string &set, const json &index, std::string &error)
  {
    return sq::writeFileAtomically ((fs::path (out_dir) / set / "index.json").string (), [&] (const std::string &tmp) {
      std::ofstream out (tmp);
      out << index.dump (2) << "\n";
      return static_cast<bool> (out);
    }, error);
  }
};
} // namespace

int
main (int argc, char **argv)
{
  Generator g;
  g.models_dir = PCL_SQ_SOURCE_DIR "/data/models";
  if (!fs::exists (g.models_dir))
    g.models_dir = "data/models";
  g.realism = "realistic";
  g.threads = 0;
  int seed = 2004;
  std::string sensor = "structured_light", sets_arg = "isolated,complex,negatives,simple";
  // A value that must be one of \a allowed.
  auto oneOf = [] (std::string &value, std::vector<std::string> allowed, const std::string &message) {
    return [&value, allowed, message] (const std::string &text, std::string &why) {
      if (std::find (allowed.begin (), allowed.end (), text) == allowed.end ())
      {
        why = message;
        return false;
      }
      value = text;
      return true;
    };
  };
  pcl_sq_tools::OptionTable table (
      kTool,
      "Regenerate the benchmark sets deterministically (scene files, organized scans with ground-truth\n"
      "labels, ground-truth superquadrics, JSON sidecars and an index.json per set).\n\n"
      "Usage: pcl_sq_make_sets out_dir [options]\n\n"
      "Scans are 450 x 450, range noise 0.2 mm, projector shadows on; the 'simple' set uses ideal parts.\n"
      "-sensor kinect: the set 'tabletop' (12 scenes, -sets tabletop), units m, the scene files' \"sensor\":\n"
      "{\"model\": \"kinect\"} defaults (docs/formats/scene_format.md): depth noise 1.425e-3 z^2, 1/8 px disparity steps,\n"
      "depth 0.5-4 m, no depth at edges, IR projector shadows. people_learn (40 scans) and people (20 scenes, 1-5\n"
      "people, clutter): the human model (human.json in -models) 2.4-3.8 m from a sensor 1-1.6 m high; people\n"
      "also writes X.people.json (per person and part: pixels in the scan, pixels when alone; fully_visible).\n");
  table.section ("Options:");
  table.add ("-sets", "a,b,...", sets_arg,
             "isolated, complex, negatives, simple; -sensor kinect: tabletop, people_learn, people")
      .showDefault ("-sets", "the first four; tabletop");
  table.add ("-models", "DIR", g.models_dir, "directory with figurine.json, h_object.json (and human.json for people)");
  table.add ("-seed", "S", seed, "base seed; the same seed gives the same sets", 0);
  table.custom ("-realism", "L", "ideal or realistic parts for isolated/complex/negatives/tabletop", g.realism,
                oneOf (g.realism, {"ideal", "realistic"}, "must be 'ideal' or 'realistic'"));
  table.custom ("-sensor", "S", "structured_light (mm) or kinect (metres, 640 x 480 Kinect-like scans)",
                sensor, oneOf (sensor, {"structured_light", "kinect"}, "must be 'structured_light' or 'kinect'"));
  table.add ("-scenes", "N", g.max_scenes, "only the first N scenes of each people set (the same scenes)", 1, 1000)
      .showDefault ("-scenes", "all");
  table.add ("-threads", "N", g.threads, "scanner threads, 0 = all cores (the output does not depend on it)", 0, 1024);
  if (const int status = table.handleHelp (argc, argv); status >= 0)
    return status;
  std::vector<std::string> positional;
  if (!table.parse (argc, argv, positional))
    return 1;
  if (positional.size () != 1)
    return pcl_sq_tools::fail (kTool, "expected one output directory, got " + std::to_string (positional.size ()) +
                                          " arguments that are not options (see -h)");
  g.out_dir = positional[0];
  g.seed = static_cast<std::uint64_t> (seed);
  const bool kinect = sensor == "kinect";
  if (kinect && !table.given ("-sets"))
    sets_arg = "tabletop";
  std::vector<std::string> sets;
  std::stringstream ss (sets_arg);
  for (std::string s; std::getline (ss, s, ',');)
  {
    if (kinect && s != "tabletop" && s != "people_learn" && s != "people")
      return pcl_sq_tools::fail (kTool, "unknown set '" + s + "' for -sensor kinect (tabletop, people_learn, people)");
    if (!kinect && s != "isolated" && s != "complex" && s != "negatives" && s != "simple")
      return pcl_sq_tools::fail (kTool, "unknown set '" + s + "' (isolated, complex, negatives, simple; "
                                        "tabletop, people_learn, people with -sensor kinect)");
    sets.push_back (s);
  }
  std::string error;
  if (!sq::loadObjectModel ((fs::path (g.models_dir) / "figurine.json").string (), g.figurine, error))
    return pcl_sq_tools::fail (kTool, error);
  for (const std::string &set : sets)
    if (set.rfind ("people", 0) == 0 && g.human.parts.empty () &&
        !sq::loadObjectModel ((fs::path (g.models_dir) / "human.json").string (), g.human, error))
      return pcl_sq_tools::fail (kTool, error);
  g.models_dir = fs::absolute (g.models_dir).string ();
  for (const std::string &set : sets)
  {
    std::error_code ec;
    fs::create_directories (fs::path (g.out_dir) / set, ec);
    if (ec)
      return pcl_sq_tools::fail (kTool, "cannot create " + (fs::path (g.out_dir) / set).string () + ": " + ec.message ());
    pcl_sq_tools::Stage stage ("Generating", set);
    print_info ("\n");
    bool ok = false;
    if (set == "isolated")
      ok = g.isolated (error);
    else if (set == "complex")
      ok = g.cluttered ("complex", 20, true, error);
    else if (set == "negatives")
      ok = g.cluttered ("negatives", 10, false, error);
    else if (set == "tabletop")
      ok = g.tabletop (error);
    else if (set == "people_learn")
      ok = g.people ("people_learn", 40, false, error);
    else if (set == "people")
      ok = g.people ("people", 20, true, error);
    else
      ok = g.simple (error);
    if (!ok)
      return pcl_sq_tools::fail (kTool, set + ": " + error);
    stage.done ();
  }
  return 0;
}
