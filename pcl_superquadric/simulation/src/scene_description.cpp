/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/simulation/scene_description.h>
#include <pcl/superquadric/common/euler_zyz.h>
#include <pcl/superquadric/common/input_limits.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace pcl
{
namespace superquadric
{
namespace
{
using nlohmann::json;

constexpr double kDegToRad = M_PI / 180.0;

std::string
num (double v)
{
  std::ostringstream ss;
  ss << v;
  return ss.str ();
}

struct Parser
{
  std::string error;

  bool
  fail (const std::string &path, const std::string &why)
  {
    error = path + ": " + why;
    return false;
  }

  static std::string
  key (const std::string &path, const std::string &k)
  {
    return path.empty () ? k : path + "." + k;
  }

  static std::string
  index (const std::string &path, std::size_t i)
  {
    return path + "[" + std::to_string (i) + "]";
  }

  bool
  checkKeys (const json &j, const std::string &path, const std::set<std::string> &allowed)
  {
    if (!j.is_object ())
      return fail (path.empty () ? "(top level)" : path, "must be a JSON object");
    for (auto it = j.begin (); it != j.end (); ++it)
      if (!allowed.count (it.key ()))
      {
        std::string list;
        for (const std::string &a : allowed)
          list += (list.empty () ? "" : ", ") + a;
        return fail (key (path, it.key ()), "unknown key (allowed: " + list + ")");
      }
    return true;
  }

  bool
  number (const json &j, const std::string &path, double &out)
  {
    if (!j.is_number ())
      return fail (path, "must be a number");
    out = j.get<double> ();
    if (!std::isfinite (out))
      return fail (path, "must be finite");
    if (!isPlausibleInput (out))
      return fail (path, "must be within +-1e15, got " + num (out));
    return true;
  }

  bool
  vector (const json &j, const std::string &path, int n, Eigen::VectorXd &out)
  {
    if (!j.is_array () || static_cast<int> (j.size ()) != n)
      return fail (path, "must be an array of " + std::to_string (n) + " numbers");
    out.resize (n);
    for (int i = 0; i < n; ++i)
      if (!number (j[i], index (path, i), out[i]))
        return false;
    return true;
  }

  bool
  vec3 (const json &j, const std::string &path, Eigen::Vector3d &out)
  {
    Eigen::VectorXd v;
    if (!vector (j, path, 3, v))
      return false;
    out = v;
    return true;
  }

  /** Optional key: leaves \a out unchanged when absent. */
  bool
  optVec3 (const json &j, const std::string &path, const char *k, Eigen::Vector3d &out)
  {
    return !j.contains (k) || vec3 (j[k], key (path, k), out);
  }

  bool
  optNumber (const json &j, const std::string &path, const char *k, double &out)
  {
    return !j.contains (k) || number (j[k], key (path, k), out);
  }

  bool
  positive3 (const json &j, const std::string &path, Eigen::Vector3d &out)
  {
    if (!vec3 (j, path, out))
      return false;
    for (int i = 0; i < 3; ++i)
      if (!(out[i] > 0.0))
        return fail (index (path, i), "must be positive, got " + num (out[i]));
    return true;
  }

  bool
  pose (const json &j, const std::string &path, Eigen::Isometry3d &out)
  {
    Eigen::Vector3d t = Eigen::Vector3d::Zero (), euler = Eigen::Vector3d::Zero ();
    if (!optVec3 (j, path, "t", t) || !optVec3 (j, path, "euler_zyz_deg", euler))
      return false;
    out = Eigen::Isometry3d::Identity ();
    out.linear () = rotationFromEulerZYZ (euler * kDegToRad);
    out.translation () = t;
    return true;
  }

  bool
  object (const json &j, const std::string &path, const std::string &base_dir, const std::string &scene_units,
          SceneObject &obj)
  {
    if (!checkKeys (j, path, {"model", "pose", "joint_angles_deg"}))
      return false;
    if (!j.contains ("model"))
      return fail (key (path, "model"), "missing (the model file, relative to the scene file)");
    if (!j["model"].is_string () || j["model"].get<std::string> ().empty ())
      return fail (key (path, "model"), "must be a non-empty string");
    obj.model_file = j["model"].get<std::string> ();
    obj.model_path = (obj.model_file[0] == '/' || base_dir.empty ()) ? obj.model_file : base_dir + "/" + obj.model_file;
    std::string why;
    if (!loadObjectModel (obj.model_path, obj.model, why))
      return fail (key (path, "model"), "cannot load '" + obj.model_file + "': " + why);
    if (obj.model.units != scene_units)
      return fail (key (path, "model"), "'" + obj.model_file + "' is in '" + obj.model.units +
                                            "' but the scene is in '" + scene_units + "'");
    if (j.contains ("pose"))
    {
      const std::string p = key (path, "pose");
      if (!checkKeys (j["pose"], p, {"t", "euler_zyz_deg"}) || !pose (j["pose"], p, obj.pose))
        return false;
    }
    if (j.contains ("joint_angles_deg"))
    {
      const std::string p = key (path, "joint_angles_deg");
      const json &ja = j["joint_angles_deg"];
      if (!ja.is_object ())
        return fail (p, "must be an object {\"part name\": [phi, theta, psi], ...}");
      for (auto it = ja.begin (); it != ja.end (); ++it)
      {
        const std::string pk = key (p, it.key ());
        if (obj.model.partIndex (it.key ()) < 0)
          return fail (pk, "unknown part '" + it.key () + "' of model '" + obj.model.name + "'");
        const Joint *joint = obj.model.parentJoint (it.key ());
        if (!joint)
          return fail (pk, "'" + it.key () + "' is the central part (it has no joint; use the pose)");
        if (joint->type == JointType::RIGID)
          return fail (pk, "the joint of '" + it.key () + "' is rigid");
        Eigen::Vector3d angles;
        if (!vec3 (it.value (), pk, angles))
          return false;
        obj.joint_angles[it.key ()] = angles * kDegToRad;
      }
    }
    return true;
  }

  /** Kinect defaults (metres) in scene units: \a metre = scene units per metre. */
  static void
  setKinectDefaults (SensorDescription &s, double metre)
  {
    s.model = SensorModel::KINECT;
    s.kinect = KinectDepthModel ();
    s.width = 640;
    s.height = 480;
    s.fov_deg = 2.0 * std::atan (320.0 / s.kinect.focal_px) / kDegToRad;
    s.position = Eigen::Vector3d (0.0, -0.9, 0.8) * metre;
    s.look_at = Eigen::Vector3d (0.0, 0.0, 0.05) * metre;
    s.max_range = 10.0 * metre;
    s.kinect.baseline *= metre;
    s.kinect.min_depth *= metre;
    s.kinect.max_depth *= metre;
    s.kinect.sigma_coefficient /= metre;
  }

  bool
  kinect (const json &j, const std::string &path, KinectDepthModel &k)
  {
    if (!checkKeys (j, path, {"focal_px", "baseline", "disparity_step_px", "sigma_coefficient", "min_depth",
                              "max_depth", "edge_jump", "edge_width_px", "projector_shadows"}))
      return false;
    if (!optNumber (j, path, "focal_px", k.focal_px) || !optNumber (j, path, "baseline", k.baseline) ||
        !optNumber (j, path, "disparity_step_px", k.disparity_step_px) ||
        !optNumber (j, path, "sigma_coefficient", k.sigma_coefficient) ||
        !optNumber (j, path, "min_depth", k.min_depth) || !optNumber (j, path, "max_depth", k.max_depth) ||
        !optNumber (j, path, "edge_jump", k.edge_jump))
      return false;
    if (!(k.focal_px > 0.0))
      return fail (key (path, "focal_px"), "must be positive");
    if (!(k.baseline > 0.0))
      return fail (key (path, "baseline"), "must be positive");
    if (!(k.disparity_step_px >= 0.0 && k.disparity_step_px <= 100.0))
      return fail (key (path, "disparity_step_px"), "must be in [0, 100]");
    if (!(k.sigma_coefficient >= 0.0))
      return fail (key (path, "sigma_coefficient"), "must be non-negative");
    if (!(k.min_depth >= 0.0))
      return fail (key (path, "min_depth"), "must be non-negative");
    if (!(k.max_depth > k.min_depth))
      return fail (key (path, "max_depth"), "must be greater than min_depth");
    if (!(k.edge_jump > 0.0))
      return fail (key (path, "edge_jump"), "must be positive");
    if (j.contains ("edge_width_px"))
    {
      if (!j["edge_width_px"].is_number_integer () || j["edge_width_px"].get<long long> () < 0 ||
          j["edge_width_px"].get<long long> () > 16)
        return fail (key (path, "edge_width_px"), "must be an integer in [0, 16]");
      k.edge_width_px = j["edge_width_px"].get<int> ();
    }
    if (j.contains ("projector_shadows"))
    {
      if (!j["projector_shadows"].is_boolean ())
        return fail (key (path, "projector_shadows"), "must be true or false");
      k.projector_shadows = j["projector_shadows"].get<bool> ();
    }
    return true;
  }

  bool
  parse (const json &root, const std::string &base_dir, SceneDescription &scene)
  {
    if (!checkKeys (root, "", {"format", "version", "units", "objects", "superquadrics", "planes", "boxes",
                               "sensor", "noise", "shadows", "realism", "seed"}))
      return false;
    if (!root.contains ("format"))
      return fail ("format", "missing (must be \"pcl_superquadric.scene\")");
    if (!root["format"].is_string () || root["format"].get<std::string> () != "pcl_superquadric.scene")
      return fail ("format", "must be \"pcl_superquadric.scene\"");
    if (!root.contains ("version"))
      return fail ("version", "missing (must be 1)");
    if (!root["version"].is_number_integer () || root["version"].get<long long> () != 1)
      return fail ("version", "unsupported version (this library reads version 1)");
    double unit_scale = 1.0; // default sensor geometry is in mm
    if (root.contains ("units"))
    {
      if (!root["units"].is_string ())
        return fail ("units", "must be a string: \"mm\", \"cm\" or \"m\"");
      scene.units = root["units"].get<std::string> ();
      if (scene.units == "mm")
        unit_scale = 1.0;
      else if (scene.units == "cm")
        unit_scale = 0.1;
      else if (scene.units == "m")
        unit_scale = 0.001;
      else
        return fail ("units", "must be \"mm\", \"cm\" or \"m\", got '" + scene.units + "'");
    }
    scene.sensor.position *= unit_scale;
    scene.sensor.look_at *= unit_scale;
    scene.sensor.max_range *= unit_scale;

    const auto array = [&] (const char *k) -> const json * {
      if (!root.contains (k))
        return nullptr;
      return &root[k];
    };
    if (const json *objects = array ("objects"))
    {
      if (!objects->is_array ())
        return fail ("objects", "must be an array");
      if (objects->size () > 999)
        return fail ("objects", "at most 999 objects");
      for (std::size_t i = 0; i < objects->size (); ++i)
      {
        SceneObject obj;
        if (!object ((*objects)[i], index ("objects", i), base_dir, scene.units, obj))
          return false;
        if (obj.model.parts.size () > 98)
          return fail (index ("objects", i) + ".model", "at most 98 parts per object model");
        scene.objects.push_back (std::move (obj));
      }
    }
    if (const json *sqs = array ("superquadrics"))
    {
      if (!sqs->is_array ())
        return fail ("superquadrics", "must be an array");
      for (std::size_t i = 0; i < sqs->size (); ++i)
      {
        const std::string p = index ("superquadrics", i);
        const json &j = (*sqs)[i];
        if (!checkKeys (j, p, {"a", "e", "t", "euler_zyz_deg"}))
          return false;
        if (!j.contains ("a"))
          return fail (key (p, "a"), "missing (the semi-axes a1, a2, a3)");
        if (!j.contains ("e"))
          return fail (key (p, "e"), "missing (the shape exponents e1, e2)");
        Eigen::Vector3d a;
        Eigen::VectorXd e;
        if (!positive3 (j["a"], key (p, "a"), a) || !vector (j["e"], key (p, "e"), 2, e))
          return false;
        for (int k = 0; k < 2; ++k)
          if (!(e[k] >= 0.05 && e[k] <= 4.0))
            return fail (index (key (p, "e"), k), "must be in [0.05, 4], got " + num (e[k]));
        Eigen::Isometry3d pose_;
        if (!pose (j, p, pose_))
          return false;
        scene.superquadrics.emplace_back (a, e[0], e[1], pose_.translation (), pose_.linear ());
      }
    }
    if (const json *planes = array ("planes"))
    {
      if (!planes->is_array ())
        return fail ("planes", "must be an array");
      for (std::size_t i = 0; i < planes->size (); ++i)
      {
        const std::string p = index ("planes", i);
        const json &j = (*planes)[i];
        if (!checkKeys (j, p, {"point", "normal"}))
          return false;
        ScenePlane plane;
        if (!optVec3 (j, p, "point", plane.point) || !optVec3 (j, p, "normal", plane.normal))
          return false;
        if (!(plane.normal.norm () > 1e-12))
          return fail (key (p, "normal"), "must be non-zero");
        plane.normal.normalize ();
        scene.planes.push_back (plane);
      }
    }
    if (const json *boxes = array ("boxes"))
    {
      if (!boxes->is_array ())
        return fail ("boxes", "must be an array");
      for (std::size_t i = 0; i < boxes->size (); ++i)
      {
        const std::string p = index ("boxes", i);
        const json &j = (*boxes)[i];
        if (!checkKeys (j, p, {"size", "t", "euler_zyz_deg"}))
          return false;
        if (!j.contains ("size"))
          return fail (key (p, "size"), "missing (the half extents)");
        SceneBox box;
        if (!positive3 (j["size"], key (p, "size"), box.half_extents) || !pose (j, p, box.pose))
          return false;
        scene.boxes.push_back (box);
      }
    }
    if (root.contains ("sensor"))
    {
      const json &j = root["sensor"];
      const std::string p = "sensor";
      if (!checkKeys (j, p, {"width", "height", "position", "look_at", "up", "fov_deg", "max_range", "model", "kinect"}))
        return false;
      SensorDescription &s = scene.sensor;
      if (j.contains ("model"))
      {
        const std::string model = j["model"].is_string () ? j["model"].get<std::string> () : "";
        if (model == "kinect")
          setKinectDefaults (s, unit_scale * 1000.0);
        else if (model != "structured_light")
          return fail (key (p, "model"), "must be \"structured_light\" (default) or \"kinect\"");
      }
      if (j.contains ("kinect"))
      {
        if (s.model != SensorModel::KINECT)
          return fail (key (p, "kinect"), "only with \"model\": \"kinect\"");
        if (!kinect (j["kinect"], key (p, "kinect"), s.kinect))
          return false;
      }
      for (const char *k : {"width", "height"})
        if (j.contains (k))
        {
          if (!j[k].is_number_integer () || j[k].get<long long> () < 1 || j[k].get<long long> () > 10000)
            return fail (key (p, k), "must be an integer in [1, 10000]");
          (std::string (k) == "width" ? s.width : s.height) = j[k].get<int> ();
        }
      if (!optVec3 (j, p, "position", s.position) || !optVec3 (j, p, "look_at", s.look_at) ||
          !optVec3 (j, p, "up", s.up) || !optNumber (j, p, "fov_deg", s.fov_deg) ||
          !optNumber (j, p, "max_range", s.max_range))
        return false;
      if (!(s.fov_deg > 0.0 && s.fov_deg < 179.0))
        return fail (key (p, "fov_deg"), "must be in (0, 179)");
      if (!(s.max_range > 0.0))
        return fail (key (p, "max_range"), "must be positive");
    }
    {
      const SensorDescription &s = scene.sensor;
      const Eigen::Vector3d z = s.look_at - s.position;
      if (!(z.norm () > 1e-12))
        return fail ("sensor.look_at", "must differ from the sensor position");
      if (!(z.normalized ().cross (s.up).norm () > 1e-9 * std::max (1.0, s.up.norm ())) || !(s.up.norm () > 0.0))
        return fail ("sensor.up", "must be non-zero and not parallel to the viewing direction");
    }
    if (root.contains ("noise"))
    {
      const json &j = root["noise"];
      if (!checkKeys (j, "noise", {"range_sigma"}) || !optNumber (j, "noise", "range_sigma", scene.range_sigma))
        return false;
      if (!(scene.range_sigma >= 0.0))
        return fail ("noise.range_sigma", "must be non-negative");
    }
    if (root.contains ("shadows"))
    {
      const json &j = root["shadows"];
      if (!checkKeys (j, "shadows", {"projector_offset"}))
        return false;
      if (!j.contains ("projector_offset"))
        return fail ("shadows.projector_offset", "missing (projector position relative to the sensor)");
      if (!vec3 (j["projector_offset"], "shadows.projector_offset", scene.projector_offset))
        return false;
      scene.shadows = true;
    }
    else if (scene.sensor.model == SensorModel::KINECT && scene.sensor.kinect.projector_shadows)
    {
      // The IR projector sits one baseline to the right of the IR camera (camera x axis).
      const SensorDescription &s = scene.sensor;
      const Eigen::Vector3d camera_x = (s.look_at - s.position).normalized ().cross (s.up).normalized ();
      scene.projector_offset = s.kinect.baseline * camera_x;
      scene.shadows = true;
    }
    if (root.contains ("realism"))
    {
      const json &j = root["realism"];
      const std::string p = "realism";
      if (!checkKeys (j, p, {"level", "size", "shape", "taper", "bend", "bumps"}))
        return false;
      scene.realism = DeformationLevels::ideal ();
      scene.realism_name = "ideal";
      if (j.contains ("level"))
      {
        const std::string level = j["level"].is_string () ? j["level"].get<std::string> () : "";
        if (level == "realistic")
          scene.realism = DeformationLevels::realistic ();
        else if (level != "ideal")
          return fail (key (p, "level"), "must be \"ideal\" or \"realistic\"");
        scene.realism_name = level;
      }
      DeformationLevels &r = scene.realism;
      bool custom = false;
      for (const auto &[k, v] : std::initializer_list<std::pair<const char *, double *>> {
               {"size", &r.size}, {"shape", &r.shape}, {"taper", &r.taper}, {"bend", &r.bend}, {"bumps", &r.bumps}})
        if (j.contains (k))
        {
          if (!number (j[k], key (p, k), *v))
            return false;
          if (!(*v >= 0.0))
            return fail (key (p, k), "must be non-negative");
          custom = true;
        }
      if (r.taper > 1.0)
        return fail ("realism.taper", "must be in [0, 1]");
      if (r.size >= 0.9)
        return fail ("realism.size", "must be < 0.9");
      if (r.bend > 1.5)
        return fail ("realism.bend", "must be <= 1.5 (radians over the half length)");
      if (r.bumps >= 0.5)
        return fail ("realism.bumps", "must be < 0.5");
      if (custom)
        scene.realism_name = "custom";
    }
    if (root.contains ("seed"))
    {
      if (!root["seed"].is_number_unsigned () && !(root["seed"].is_number_integer () && root["seed"].get<long long> () >= 0))
        return fail ("seed", "must be a non-negative integer");
      scene.seed = root["seed"].get<std::uint64_t> ();
    }
    return true;
  }
};

std::string
directoryOf (const std::string &path)
{
  const std::size_t slash = path.find_last_of ('/');
  if (slash == std::string::npos)
    return ".";
  if (slash == 0)
    return "/";
  return path.substr (0, slash);
}
} // namespace

bool
parseSceneDescription (const std::string &json_text, const std::string &base_dir, SceneDescription &scene,
                       std::string &error)
{
  try
  {
    json root;
    try
    {
      root = json::parse (json_text);
    }
    catch (const json::parse_error &e)
    {
      error = std::string ("not valid JSON: ") + e.what ();
      return false;
    }
    SceneDescription parsed;
    Parser parser;
    if (!parser.parse (root, base_dir, parsed))
    {
      error = parser.error;
      return false;
    }
    scene = std::move (parsed);
    return true;
  }
  catch (const std::exception &e)
  {
    error = std::string ("invalid scene: ") + e.what ();
    return false;
  }
  catch (...)
  {
    error = "invalid scene";
    return false;
  }
}

bool
loadSceneDescription (const std::string &path, SceneDescription &scene, std::string &error)
{
  try
  {
    std::ifstream in (path, std::ios::binary);
    if (!in)
    {
      error = "cannot open scene file '" + path + "'";
      return false;
    }
    std::ostringstream ss;
    ss << in.rdbuf ();
    if (in.bad ())
    {
      error = "cannot read scene file '" + path + "'";
      return false;
    }
    std::string why;
    if (!parseSceneDescription (ss.str (), directoryOf (path), scene, why))
    {
      error = "'" + path + "': " + why;
      return false;
    }
    return true;
  }
  catch (const std::exception &e)
  {
    error = "'" + path + "': " + e.what ();
    return false;
  }
}

} // namespace superquadric
} // namespace pcl
