/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/simulation/scene_description.h>
#include <pcl/superquadric/common/euler_zyz.h>

#include "json_schema.h" // pcl_superquadric/common/src (private)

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
using namespace detail::json_schema;

constexpr double kDegToRad = M_PI / 180.0;

/** "t" and "euler_zyz_deg" of \a j (identity when absent). */
Eigen::Isometry3d
parsePose (const json &j, const std::string &path)
{
  Eigen::Vector3d t = Eigen::Vector3d::Zero (), euler = Eigen::Vector3d::Zero ();
  optionalVector3 (j, path, "t", t);
  optionalVector3 (j, path, "euler_zyz_deg", euler);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity ();
  out.linear () = rotationFromEulerZYZ (euler * kDegToRad);
  out.translation () = t;
  return out;
}

void
parseObject (const json &j, const std::string &path, const std::string &base_dir, const std::string &scene_units,
             SceneObject &obj)
{
  checkKeys (j, path, {"model", "pose", "joint_angles_deg"});
  const std::string model_key = keyPath (path, "model");
  obj.model_file = getString (requireKey (j, path, "model", "the model file, relative to the scene file"), model_key);
  obj.model_path = (obj.model_file[0] == '/' || base_dir.empty ()) ? obj.model_file : base_dir + "/" + obj.model_file;
  std::string why;
  if (!loadObjectModel (obj.model_path, obj.model, why))
    fail (model_key, "cannot load '" + obj.model_file + "': " + why);
  if (obj.model.units != scene_units)
    fail (model_key, "'" + obj.model_file + "' is in '" + obj.model.units + "' but the scene is in '" + scene_units + "'");
  if (const json *pose = optionalKey (j, "pose"))
  {
    const std::string p = keyPath (path, "pose");
    checkKeys (*pose, p, {"t", "euler_zyz_deg"});
    obj.pose = parsePose (*pose, p);
  }
  if (const json *ja = optionalKey (j, "joint_angles_deg"))
  {
    const std::string p = keyPath (path, "joint_angles_deg");
    if (!ja->is_object ())
      fail (p, "must be an object {\"part name\": [phi, theta, psi], ...}");
    for (auto it = ja->begin (); it != ja->end (); ++it)
    {
      const std::string pk = keyPath (p, it.key ());
      if (obj.model.partIndex (it.key ()) < 0)
        fail (pk, "unknown part '" + it.key () + "' of model '" + obj.model.name + "'");
      const Joint *joint = obj.model.parentJoint (it.key ());
      if (!joint)
        fail (pk, "'" + it.key () + "' is the central part (it has no joint; use the pose)");
      if (joint->type == JointType::RIGID)
        fail (pk, "the joint of '" + it.key () + "' is rigid");
      obj.joint_angles[it.key ()] = getVector3 (it.value (), pk) * kDegToRad;
    }
  }
}

/** Kinect defaults (metres) in scene units: \a metre = scene units per metre. */
void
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

void
parseKinect (const json &j, const std::string &path, KinectDepthModel &k)
{
  checkKeys (j, path, {"focal_px", "baseline", "disparity_step_px", "sigma_coefficient", "min_depth", "max_depth",
                       "edge_jump", "edge_width_px", "projector_shadows"});
  optionalNumber (j, path, "focal_px", k.focal_px);
  optionalNumber (j, path, "baseline", k.baseline);
  optionalNumber (j, path, "disparity_step_px", k.disparity_step_px);
  optionalNumber (j, path, "sigma_coefficient", k.sigma_coefficient);
  optionalNumber (j, path, "min_depth", k.min_depth);
  optionalNumber (j, path, "max_depth", k.max_depth);
  optionalNumber (j, path, "edge_jump", k.edge_jump);
  if (!(k.focal_px > 0.0))
    fail (keyPath (path, "focal_px"), "must be positive");
  if (!(k.baseline > 0.0))
    fail (keyPath (path, "baseline"), "must be positive");
  if (!(k.disparity_step_px >= 0.0 && k.disparity_step_px <= 100.0))
    fail (keyPath (path, "disparity_step_px"), "must be in [0, 100]");
  if (!(k.sigma_coefficient >= 0.0))
    fail (keyPath (path, "sigma_coefficient"), "must be non-negative");
  if (!(k.min_depth >= 0.0))
    fail (keyPath (path, "min_depth"), "must be non-negative");
  if (!(k.max_depth > k.min_depth))
    fail (keyPath (path, "max_depth"), "must be greater than min_depth");
  if (!(k.edge_jump > 0.0))
    fail (keyPath (path, "edge_jump"), "must be positive");
  if (const json *w = optionalKey (j, "edge_width_px"))
    k.edge_width_px = getInteger (*w, keyPath (path, "edge_width_px"), 0, 16);
  if (const json *ps = optionalKey (j, "projector_shadows"))
    k.projector_shadows = getBoolean (*ps, keyPath (path, "projector_shadows"));
}

void
parseScene (const json &root, const std::string &base_dir, SceneDescription &scene)
{
  checkKeys (root, "", {"format", "version", "units", "objects", "superquadrics", "planes", "boxes", "sensor",
                        "noise", "shadows", "realism", "seed"});
  const json &format = requireKey (root, "", "format", "must be \"pcl_superquadric.scene\"");
  if (!format.is_string () || format.get<std::string> () != "pcl_superquadric.scene")
    fail ("format", "must be \"pcl_superquadric.scene\"");
  const json &version = requireKey (root, "", "version", "must be 1");
  if (!version.is_number_integer () || version.get<long long> () != 1)
    fail ("version", "unsupported version (this library reads version 1)");
  double unit_scale = 1.0; // default sensor geometry is in mm
  if (const json *units = optionalKey (root, "units"))
  {
    if (!units->is_string ())
      fail ("units", "must be a string: \"mm\", \"cm\" or \"m\"");
    scene.units = units->get<std::string> ();
    if (scene.units == "mm")
      unit_scale = 1.0;
    else if (scene.units == "cm")
      unit_scale = 0.1;
    else if (scene.units == "m")
      unit_scale = 0.001;
    else
      fail ("units", "must be \"mm\", \"cm\" or \"m\", got '" + scene.units + "'");
  }
  scene.sensor.position *= unit_scale;
  scene.sensor.look_at *= unit_scale;
  scene.sensor.max_range *= unit_scale;

  if (const json *objects = optionalKey (root, "objects"))
  {
    requireArray (*objects, "objects");
    if (objects->size () > 999)
      fail ("objects", "at most 999 objects");
    for (std::size_t i = 0; i < objects->size (); ++i)
    {
      SceneObject obj;
      parseObject ((*objects)[i], indexPath ("objects", i), base_dir, scene.units, obj);
      if (obj.model.parts.size () > 98)
        fail (indexPath ("objects", i) + ".model", "at most 98 parts per object model");
      scene.objects.push_back (std::move (obj));
    }
  }
  if (const json *sqs = optionalKey (root, "superquadrics"))
  {
    requireArray (*sqs, "superquadrics");
    for (std::size_t i = 0; i < sqs->size (); ++i)
    {
      const std::string p = indexPath ("superquadrics", i);
      const json &j = (*sqs)[i];
      checkKeys (j, p, {"a", "e", "t", "euler_zyz_deg"});
      const json &ja = requireKey (j, p, "a", "the semi-axes a1, a2, a3");
      const json &je = requireKey (j, p, "e", "the shape exponents e1, e2");
      const Eigen::Vector3d a = getPositiveVector3 (ja, keyPath (p, "a"));
      const std::string ep = keyPath (p, "e");
      requireArray (je, ep, 2);
      const double e[2] = {getNumber (je[0], indexPath (ep, 0)), getNumber (je[1], indexPath (ep, 1))};
      for (int k = 0; k < 2; ++k)
        if (!(e[k] >= 0.05 && e[k] <= 4.0))
          fail (indexPath (ep, k), "must be in [0.05, 4], got " + formatNumber (e[k]));
      const Eigen::Isometry3d pose = parsePose (j, p);
      scene.superquadrics.emplace_back (a, e[0], e[1], pose.translation (), pose.linear ());
    }
  }
  if (const json *planes = optionalKey (root, "planes"))
  {
    requireArray (*planes, "planes");
    for (std::size_t i = 0; i < planes->size (); ++i)
    {
      const std::string p = indexPath ("planes", i);
      const json &j = (*planes)[i];
      checkKeys (j, p, {"point", "normal"});
      ScenePlane plane;
      optionalVector3 (j, p, "point", plane.point);
      optionalVector3 (j, p, "normal", plane.normal);
      if (!(plane.normal.norm () > 1e-12))
        fail (keyPath (p, "normal"), "must be non-zero");
      plane.normal.normalize ();
      scene.planes.push_back (plane);
    }
  }
  if (const json *boxes = optionalKey (root, "boxes"))
  {
    requireArray (*boxes, "boxes");
    for (std::size_t i = 0; i < boxes->size (); ++i)
    {
      const std::string p = indexPath ("boxes", i);
      const json &j = (*boxes)[i];
      checkKeys (j, p, {"size", "t", "euler_zyz_deg"});
      SceneBox box;
      box.half_extents = getPositiveVector3 (requireKey (j, p, "size", "the half extents"), keyPath (p, "size"));
      box.pose = parsePose (j, p);
      scene.boxes.push_back (box);
    }
  }
  if (const json *sensor = optionalKey (root, "sensor"))
  {
    const json &j = *sensor;
    const std::string p = "sensor";
    checkKeys (j, p, {"width", "height", "position", "look_at", "up", "fov_deg", "max_range", "model", "kinect"});
    SensorDescription &s = scene.sensor;
    if (const json *m = optionalKey (j, "model"))
    {
      const std::string model = m->is_string () ? m->get<std::string> () : "";
      if (model == "kinect")
        setKinectDefaults (s, unit_scale * 1000.0);
      else if (model != "structured_light")
        fail (keyPath (p, "model"), "must be \"structured_light\" (default) or \"kinect\"");
    }
    if (const json *k = optionalKey (j, "kinect"))
    {
      if (s.model != SensorModel::KINECT)
        fail (keyPath (p, "kinect"), "only with \"model\": \"kinect\"");
      parseKinect (*k, keyPath (p, "kinect"), s.kinect);
    }
    for (const char *k : {"width", "height"})
      if (const json *v = optionalKey (j, k))
        (std::string (k) == "width" ? s.width : s.height) = getInteger (*v, keyPath (p, k), 1, 10000);
    optionalVector3 (j, p, "position", s.position);
    optionalVector3 (j, p, "look_at", s.look_at);
    optionalVector3 (j, p, "up", s.up);
    optionalNumber (j, p, "fov_deg", s.fov_deg);
    optionalNumber (j, p, "max_range", s.max_range);
    if (!(s.fov_deg > 0.0 && s.fov_deg < 179.0))
      fail (keyPath (p, "fov_deg"), "must be in (0, 179)");
    if (!(s.max_range > 0.0))
      fail (keyPath (p, "max_range"), "must be positive");
  }
  {
    const SensorDescription &s = scene.sensor;
    const Eigen::Vector3d z = s.look_at - s.position;
    if (!(z.norm () > 1e-12))
      fail ("sensor.look_at", "must differ from the sensor position");
    if (!(z.normalized ().cross (s.up).norm () > 1e-9 * std::max (1.0, s.up.norm ())) || !(s.up.norm () > 0.0))
      fail ("sensor.up", "must be non-zero and not parallel to the viewing direction");
  }
  if (const json *noise = optionalKey (root, "noise"))
  {
    checkKeys (*noise, "noise", {"range_sigma"});
    optionalNumber (*noise, "noise", "range_sigma", scene.range_sigma);
    if (!(scene.range_sigma >= 0.0))
      fail ("noise.range_sigma", "must be non-negative");
  }
  if (const json *shadows = optionalKey (root, "shadows"))
  {
    checkKeys (*shadows, "shadows", {"projector_offset"});
    scene.projector_offset =
        getVector3 (requireKey (*shadows, "shadows", "projector_offset", "projector position relative to the sensor"),
                    "shadows.projector_offset");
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
  if (const json *realism = optionalKey (root, "realism"))
  {
    const json &j = *realism;
    const std::string p = "realism";
    checkKeys (j, p, {"level", "size", "shape", "taper", "bend", "bumps"});
    scene.realism = DeformationLevels::ideal ();
    scene.realism_name = "ideal";
    if (const json *l = optionalKey (j, "level"))
    {
      const std::string level = l->is_string () ? l->get<std::string> () : "";
      if (level == "realistic")
        scene.realism = DeformationLevels::realistic ();
      else if (level != "ideal")
        fail (keyPath (p, "level"), "must be \"ideal\" or \"realistic\"");
      scene.realism_name = level;
    }
    DeformationLevels &r = scene.realism;
    bool custom = false;
    for (const auto &[k, v] : std::initializer_list<std::pair<const char *, double *>> {
             {"size", &r.size}, {"shape", &r.shape}, {"taper", &r.taper}, {"bend", &r.bend}, {"bumps", &r.bumps}})
      if (const json *x = optionalKey (j, k))
      {
        *v = getNumber (*x, keyPath (p, k));
        if (!(*v >= 0.0))
          fail (keyPath (p, k), "must be non-negative");
        custom = true;
      }
    if (r.taper > 1.0)
      fail ("realism.taper", "must be in [0, 1]");
    if (r.size >= 0.9)
      fail ("realism.size", "must be < 0.9");
    if (r.bend > 1.5)
      fail ("realism.bend", "must be <= 1.5 (radians over the half length)");
    if (r.bumps >= 0.5)
      fail ("realism.bumps", "must be < 0.5");
    if (custom)
      scene.realism_name = "custom";
  }
  if (const json *seed = optionalKey (root, "seed"))
  {
    if (!seed->is_number_unsigned () && !(seed->is_number_integer () && seed->get<long long> () >= 0))
      fail ("seed", "must be a non-negative integer");
    scene.seed = seed->get<std::uint64_t> ();
  }
}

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
    parseScene (root, base_dir, parsed);
    scene = std::move (parsed);
    return true;
  }
  catch (const SchemaError &e)
  {
    error = e.message;
    return false;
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
