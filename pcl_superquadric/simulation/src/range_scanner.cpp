/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/common/euler_zyz.h>
#include <pcl/superquadric/simulation/ray_casting.h>

#include <nlohmann/json.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace pcl
{
namespace superquadric
{
namespace
{
constexpr double kRadToDeg = 180.0 / M_PI;

/** Standard normal number for (seed, pixel) by Box-Muller on a counter-based hash: independent of threads. */
double
pixelGaussian (std::uint64_t seed, std::uint64_t pixel)
{
  const std::uint64_t h1 = mixHash (mixHash (seed ^ 0x5851F42D4C957F2Dull) ^ (2 * pixel));
  const std::uint64_t h2 = mixHash (h1 ^ (2 * pixel + 1));
  const double u1 = (static_cast<double> (h1 >> 11) + 1.0) * (1.0 / 9007199254740992.0); // (0, 1]
  const double u2 = static_cast<double> (h2 >> 11) * (1.0 / 9007199254740992.0);
  return std::sqrt (-2.0 * std::log (u1)) * std::cos (2.0 * M_PI * u2);
}

std::uint64_t
partSeed (std::uint64_t seed, std::uint32_t label)
{
  return mixHash (mixHash (seed) ^ (static_cast<std::uint64_t> (label) * 0x9E3779B97F4A7C15ull));
}
} // namespace

bool
ScenePrimitive::intersect (const Eigen::Vector3d &origin, const Eigen::Vector3d &direction, double t_min,
                           double t_max, double &t) const
{
  switch (kind)
  {
  case Kind::SUPERQUADRIC:
    return part.intersectRay (origin, direction, t_min, t_max, t);
  case Kind::BOX:
    return intersectRayBox (box_pose, half_extents, origin, direction, t_min, t_max, t);
  case Kind::PLANE:
    return intersectRayPlane (plane_point, plane_normal, origin, direction, t_min, t_max, t);
  }
  return false;
}

bool
RangeScanner::setScene (const SceneDescription &scene, std::string &error)
{
  ready_ = false;
  try
  {
    std::vector<ScenePrimitive> primitives;
    std::vector<SuperquadricPart> gt_parts;
    std::vector<PartDeformation> gt_deformations;
    std::vector<ObjectGroundTruth> gt_objects;
    const auto addPart = [&] (const Superquadric &ideal, std::uint32_t label) {
      ScenePrimitive prim;
      prim.kind = ScenePrimitive::Kind::SUPERQUADRIC;
      prim.label = label;
      prim.part = makeDeformedPart (ideal, scene.realism, partSeed (scene.seed, label));
      prim.bounds = prim.part.worldBounds ();
      SuperquadricPart gt;
      gt.model = prim.part.superquadric ();
      gt.label = label;
      gt.type = PartModelType::SUPERQUADRIC;
      gt_parts.push_back (gt);
      gt_deformations.push_back (prim.part.deformation ());
      primitives.push_back (std::move (prim));
    };
    for (std::size_t o = 0; o < scene.objects.size (); ++o)
    {
      const SceneObject &obj = scene.objects[o];
      const std::vector<Superquadric> parts = forwardKinematics (obj.model, obj.pose, obj.joint_angles);
      if (parts.size () != obj.model.parts.size ())
      {
        error = "objects[" + std::to_string (o) + "]: forward kinematics of model '" + obj.model.name +
                "' gave " + std::to_string (parts.size ()) + " parts, expected " +
                std::to_string (obj.model.parts.size ());
        return false;
      }
      ObjectGroundTruth gt;
      gt.model_name = obj.model.name;
      gt.model_file = obj.model_file;
      gt.pose = obj.pose;
      gt.joint_angles = obj.joint_angles;
      for (std::size_t p = 0; p < parts.size (); ++p)
      {
        if (!parts[p].isValid ())
        {
          error = "objects[" + std::to_string (o) + "]: part '" + obj.model.parts[p].name + "' is not valid";
          return false;
        }
        const std::uint32_t label = scan_labels::objectPart (o, p);
        addPart (parts[p], label);
        gt.part_names.push_back (obj.model.parts[p].name);
        gt.part_labels.push_back (label);
      }
      gt_objects.push_back (std::move (gt));
    }
    for (std::size_t s = 0; s < scene.superquadrics.size (); ++s)
    {
      if (!scene.superquadrics[s].isValid ())
      {
        error = "superquadrics[" + std::to_string (s) + "]: not a valid superquadric";
        return false;
      }
      addPart (scene.superquadrics[s], scan_labels::superquadric (s));
    }
    for (std::size_t b = 0; b < scene.boxes.size (); ++b)
    {
      const SceneBox &box = scene.boxes[b];
      ScenePrimitive prim;
      prim.kind = ScenePrimitive::Kind::BOX;
      prim.label = scan_labels::box (b);
      prim.box_pose = box.pose;
      prim.half_extents = box.half_extents;
      for (int c = 0; c < 8; ++c)
        prim.bounds.extend (box.pose * Eigen::AlignedBox3d (-box.half_extents, box.half_extents)
                                           .corner (static_cast<Eigen::AlignedBox3d::CornerType> (c)));
      SuperquadricPart gt;
      gt.model = Superquadric (box.half_extents, 0.1, 0.1, box.pose.translation (), box.pose.linear ());
      gt.label = prim.label;
      gt_parts.push_back (gt);
      gt_deformations.emplace_back ();
      primitives.push_back (std::move (prim));
    }
    for (const ScenePlane &plane : scene.planes)
    {
      ScenePrimitive prim;
      prim.kind = ScenePrimitive::Kind::PLANE;
      prim.label = scan_labels::kBackground;
      prim.plane_point = plane.point;
      prim.plane_normal = plane.normal.normalized ();
      primitives.push_back (std::move (prim));
    }
    const SensorDescription &s = scene.sensor;
    const Eigen::Vector3d z = (s.look_at - s.position).normalized ();
    const Eigen::Vector3d x = z.cross (s.up).normalized ();
    const Eigen::Vector3d y = z.cross (x);
    if (!x.allFinite () || !z.allFinite () || s.width < 1 || s.height < 1 || !(s.fov_deg > 0.0 && s.fov_deg < 179.0))
    {
      error = "sensor: invalid geometry (position, look_at, up, fov_deg, width, height)";
      return false;
    }
    camera_rotation_.col (0) = x;
    camera_rotation_.col (1) = y;
    camera_rotation_.col (2) = z;
    focal_ = 0.5 * s.width / std::tan (0.5 * s.fov_deg * M_PI / 180.0);
    scene_ = scene;
    primitives_ = std::move (primitives);
    gt_parts_ = std::move (gt_parts);
    gt_deformations_ = std::move (gt_deformations);
    gt_objects_ = std::move (gt_objects);
    ready_ = true;
    return true;
  }
  catch (const std::exception &e)
  {
    error = std::string ("cannot set up the scene: ") + e.what ();
    return false;
  }
}

Eigen::Vector3d
RangeScanner::pixelDirection (int u, int v) const
{
  const Eigen::Vector3d c ((u + 0.5 - 0.5 * scene_.sensor.width) / focal_,
                           (v + 0.5 - 0.5 * scene_.sensor.height) / focal_, 1.0);
  return (camera_rotation_ * c).normalized ();
}

bool
RangeScanner::castRay (const Eigen::Vector3d &origin, const Eigen::Vector3d &direction, double t_min,
                       double t_max, double &t, std::uint32_t &label) const
{
  thread_local std::vector<std::pair<double, std::size_t>> candidates;
  candidates.clear ();
  double best = t_max;
  bool hit = false;
  for (std::size_t i = 0; i < primitives_.size (); ++i)
  {
    const ScenePrimitive &prim = primitives_[i];
    if (prim.kind == ScenePrimitive::Kind::PLANE)
    {
      double tp;
      if (prim.intersect (origin, direction, t_min, best, tp))
      {
        best = tp;
        label = prim.label;
        hit = true;
      }
      continue;
    }
    double t0, t1;
    if (intersectRayAlignedBox (origin, direction, prim.bounds, t0, t1) && t1 >= t_min && t0 <= best)
      candidates.emplace_back (std::max (t0, t_min), i);
  }
  std::sort (candidates.begin (), candidates.end ());
  for (const auto &[t_enter, i] : candidates)
  {
    if (t_enter > best)
      break;
    double tp;
    if (primitives_[i].intersect (origin, direction, t_min, best, tp) && tp <= best)
    {
      best = tp;
      label = primitives_[i].label;
      hit = true;
    }
  }
  if (hit)
    t = best;
  return hit;
}

bool
RangeScanner::occluded (const Eigen::Vector3d &origin, const Eigen::Vector3d &direction, double t_min,
                        double t_max) const
{
  for (const ScenePrimitive &prim : primitives_)
  {
    double t0, t1, tp;
    if (prim.kind != ScenePrimitive::Kind::PLANE &&
        !(intersectRayAlignedBox (origin, direction, prim.bounds, t0, t1) && t1 >= t_min && t0 <= t_max))
      continue;
    if (prim.intersect (origin, direction, t_min, t_max, tp))
      return true;
  }
  return false;
}

bool
RangeScanner::scan (ScanResult &result, std::string &error, int threads) const
{
  if (!ready_)
  {
    error = "no scene set (call setScene first)";
    return false;
  }
  try
  {
    const SensorDescription &s = scene_.sensor;
    const int width = s.width, height = s.height;
    pcl::PointCloud<pcl::PointXYZL> cloud;
    cloud.width = static_cast<std::uint32_t> (width);
    cloud.height = static_cast<std::uint32_t> (height);
    cloud.is_dense = false;
    cloud.points.resize (static_cast<std::size_t> (width) * height);
    const std::size_t n_pixels = cloud.points.size ();
    std::vector<unsigned char> shadowed (n_pixels, 0), edge (n_pixels, 0), out_of_range (n_pixels, 0);
    const double nan_d = std::numeric_limits<double>::quiet_NaN ();
    // Pass 1: the nearest hit of every pixel (NaN: none) and its projector shadow.
    std::vector<double> hit_t (n_pixels, nan_d);
    std::vector<std::uint32_t> hit_label (n_pixels, scan_labels::kBackground);
    const Eigen::Vector3d origin = s.position;
    const Eigen::Vector3d projector = s.position + scene_.projector_offset;
    const float nan = std::numeric_limits<float>::quiet_NaN ();
    const int n_threads = threads > 0 ? threads : omp_get_max_threads ();

#pragma omp parallel for schedule(dynamic, 1) num_threads(n_threads)
    for (int v = 0; v < height; ++v)
    {
      for (int u = 0; u < width; ++u)
      {
        const std::size_t idx = static_cast<std::size_t> (v) * width + u;
        const Eigen::Vector3d d = pixelDirection (u, v);
        double t;
        std::uint32_t label = 0;
        if (!castRay (origin, d, 0.0, s.max_range, t, label))
          continue;
        hit_t[idx] = t;
        hit_label[idx] = label;
        const Eigen::Vector3d p = origin + t * d;
        if (scene_.shadows)
        {
          const Eigen::Vector3d to = projector - p;
          const double dist = to.norm ();
          if (dist > 0.0)
          {
            const double eps = 1e-5 * std::max (1.0, t);
            if (dist > 2.0 * eps && occluded (p, to / dist, eps, dist - eps))
              shadowed[idx] = 1;
          }
        }
      }
    }

    // Kinect: true depth along the optical axis of every hit, for the edge test.
    const bool kinect = s.model == SensorModel::KINECT;
    const KinectDepthModel &k = s.kinect;
    std::vector<double> depth;
    if (kinect)
    {
      depth.assign (n_pixels, nan_d);
      for (int v = 0; v < height; ++v)
        for (int u = 0; u < width; ++u)
        {
          const std::size_t idx = static_cast<std::size_t> (v) * width + u;
          if (std::isfinite (hit_t[idx]))
            depth[idx] = hit_t[idx] * pixelDirection (u, v).dot (camera_rotation_.col (2));
        }
    }
    // The jump threshold is per native pixel: a coarser image (smaller focal length) allows larger jumps.
    const double edge_jump = k.edge_jump * std::max (1.0, k.focal_px / focal_);
    const auto nearDepthJump = [&] (int u, int v, double z) {
      for (int dv = -k.edge_width_px; dv <= k.edge_width_px; ++dv)
        for (int du = -k.edge_width_px; du <= k.edge_width_px; ++du)
        {
          const int uu = u + du, vv = v + dv;
          if ((du == 0 && dv == 0) || uu < 0 || vv < 0 || uu >= width || vv >= height)
            continue;
          const double zn = depth[static_cast<std::size_t> (vv) * width + uu];
          if (!std::isfinite (zn) || std::abs (zn - z) > edge_jump * std::min (z, zn))
            return true;
        }
      return false;
    };
    const std::uint64_t depth_seed = mixHash (scene_.seed ^ 0x4B696E6563744431ull);

    // Pass 2: measured points.
#pragma omp parallel for schedule(dynamic, 1) num_threads(n_threads)
    for (int v = 0; v < height; ++v)
    {
      for (int u = 0; u < width; ++u)
      {
        const std::size_t idx = static_cast<std::size_t> (v) * width + u;
        pcl::PointXYZL &pt = cloud.points[idx];
        pt.x = pt.y = pt.z = nan;
        pt.label = scan_labels::kBackground;
        const double t = hit_t[idx];
        if (!std::isfinite (t) || shadowed[idx])
          continue;
        const Eigen::Vector3d d = pixelDirection (u, v);
        double tn = t;
        if (kinect)
        {
          const double z = depth[idx];
          if (z < k.min_depth || z > k.max_depth)
          {
            out_of_range[idx] = 1;
            continue;
          }
          if (k.edge_width_px > 0 && nearDepthJump (u, v, z))
          {
            edge[idx] = 1;
            continue;
          }
          double zn = z + k.sigma_coefficient * z * z * pixelGaussian (depth_seed, idx);
          if (k.disparity_step_px > 0.0)
          {
            const double fb = k.focal_px * k.baseline;
            const double disparity = std::round (fb / zn / k.disparity_step_px) * k.disparity_step_px;
            zn = disparity > 0.0 ? fb / disparity : nan_d;
          }
          if (!(zn >= k.min_depth && zn <= k.max_depth))
          {
            out_of_range[idx] = 1;
            continue;
          }
          tn = t * (zn / z);
        }
        if (scene_.range_sigma > 0.0)
          tn += scene_.range_sigma * pixelGaussian (scene_.seed, idx);
        const Eigen::Vector3d q = origin + tn * d;
        pt.x = static_cast<float> (q.x ());
        pt.y = static_cast<float> (q.y ());
        pt.z = static_cast<float> (q.z ());
        pt.label = hit_label[idx];
      }
    }

    ScanResult out;
    out.parts = gt_parts_;
    out.deformations = gt_deformations_;
    out.objects = gt_objects_;
    std::unordered_map<std::uint32_t, std::size_t> by_label;
    for (std::size_t i = 0; i < out.parts.size (); ++i)
      by_label[out.parts[i].label] = i;
    for (std::size_t i = 0; i < cloud.points.size (); ++i)
    {
      out.shadowed_pixels += shadowed[i];
      out.edge_pixels += edge[i];
      out.out_of_range_pixels += out_of_range[i];
      const pcl::PointXYZL &pt = cloud.points[i];
      if (!std::isfinite (pt.x))
        continue;
      if (pt.label == scan_labels::kBackground)
        ++out.plane_pixels;
      else
      {
        const auto it = by_label.find (pt.label);
        if (it != by_label.end ())
          ++out.parts[it->second].support;
      }
    }
    cloud.sensor_origin_ = Eigen::Vector4f (static_cast<float> (origin.x ()), static_cast<float> (origin.y ()),
                                            static_cast<float> (origin.z ()), 0.0f);
    cloud.sensor_orientation_ = Eigen::Quaternionf (camera_rotation_.cast<float> ());
    out.cloud = std::move (cloud);
    result = std::move (out);
    return true;
  }
  catch (const std::exception &e)
  {
    error = std::string ("scan failed: ") + e.what ();
    return false;
  }
}

bool
renderScene (const SceneDescription &scene, ScanResult &result, std::string &error, int threads)
{
  RangeScanner scanner;
  return scanner.setScene (scene, error) && scanner.scan (result, error, threads);
}

namespace
{
nlohmann::ordered_json
vec (const Eigen::Vector3d &v)
{
  return nlohmann::ordered_json::array ({v.x (), v.y (), v.z ()});
}

nlohmann::ordered_json
superquadricJson (const SuperquadricPart &part, const PartDeformation &def)
{
  const Superquadric &sq = part.model;
  nlohmann::ordered_json j;
  j["label"] = part.label;
  j["support"] = part.support;
  j["a"] = vec (sq.getSize ());
  j["e"] = nlohmann::ordered_json::array ({sq.getEpsilon1 (), sq.getEpsilon2 ()});
  j["t"] = vec (sq.getTranslation ());
  j["euler_zyz_deg"] = vec (sq.getEulerZYZ () * kRadToDeg);
  nlohmann::ordered_json d;
  d["taper"] = nlohmann::ordered_json::array ({def.taper_x, def.taper_y});
  d["bend_curvature"] = def.bend_curvature;
  d["bump_amplitude"] = def.waves.empty () ? 0.0 : def.bump_amplitude;
  j["deformation"] = d;
  return j;
}
} // namespace

std::string
groundTruthToJson (const SceneDescription &scene, const ScanResult &result)
{
  try
  {
    using json = nlohmann::ordered_json;
    json root;
    root["format"] = "pcl_superquadric.scan_ground_truth";
    root["version"] = 1;
    root["units"] = scene.units;
    root["seed"] = scene.seed;
    root["realism"] = {{"level", scene.realism_name},
                       {"size", scene.realism.size},
                       {"shape", scene.realism.shape},
                       {"taper", scene.realism.taper},
                       {"bend", scene.realism.bend},
                       {"bumps", scene.realism.bumps}};
    root["sensor"] = {{"width", scene.sensor.width},     {"height", scene.sensor.height},
                      {"position", vec (scene.sensor.position)}, {"look_at", vec (scene.sensor.look_at)},
                      {"up", vec (scene.sensor.up)},      {"fov_deg", scene.sensor.fov_deg},
                      {"max_range", scene.sensor.max_range}};
    if (scene.sensor.model == SensorModel::KINECT)
    {
      const KinectDepthModel &k = scene.sensor.kinect;
      root["sensor"]["model"] = "kinect";
      root["sensor"]["kinect"] = {{"focal_px", k.focal_px},
                                  {"baseline", k.baseline},
                                  {"disparity_step_px", k.disparity_step_px},
                                  {"sigma_coefficient", k.sigma_coefficient},
                                  {"min_depth", k.min_depth},
                                  {"max_depth", k.max_depth},
                                  {"edge_jump", k.edge_jump},
                                  {"edge_width_px", k.edge_width_px},
                                  {"projector_shadows", k.projector_shadows}};
    }
    root["noise"] = {{"range_sigma", scene.range_sigma}};
    if (scene.shadows)
      root["shadows"] = {{"projector_offset", vec (scene.projector_offset)}};
    root["label_scheme"] = "0 = background/planes; object o part p: o*100+p+1; free superquadric s: 100000+s+1; "
                           "box b: 200000+b+1";
    root["plane_pixels"] = result.plane_pixels;
    root["shadowed_pixels"] = result.shadowed_pixels;
    if (scene.sensor.model == SensorModel::KINECT)
    {
      root["edge_pixels"] = result.edge_pixels;
      root["out_of_range_pixels"] = result.out_of_range_pixels;
    }
    std::unordered_map<std::uint32_t, std::size_t> by_label;
    for (std::size_t i = 0; i < result.parts.size (); ++i)
      by_label[result.parts[i].label] = i;
    const auto partJson = [&] (std::uint32_t label) {
      const auto it = by_label.find (label);
      if (it == by_label.end ())
        return json ();
      const PartDeformation def = it->second < result.deformations.size () ? result.deformations[it->second]
                                                                           : PartDeformation ();
      return superquadricJson (result.parts[it->second], def);
    };
    json objects = json::array ();
    for (const ObjectGroundTruth &obj : result.objects)
    {
      json o;
      o["model"] = obj.model_file;
      o["model_name"] = obj.model_name;
      o["pose"] = {{"t", vec (obj.pose.translation ())},
                   {"euler_zyz_deg", vec (eulerZYZFromRotation (obj.pose.linear ()) * kRadToDeg)}};
      json angles = json::object ();
      for (const auto &[name, a] : obj.joint_angles)
        angles[name] = vec (a * kRadToDeg);
      o["joint_angles_deg"] = angles;
      json parts = json::array ();
      for (std::size_t p = 0; p < obj.part_labels.size (); ++p)
      {
        json pj = partJson (obj.part_labels[p]);
        pj["name"] = p < obj.part_names.size () ? obj.part_names[p] : "";
        parts.push_back (pj);
      }
      o["parts"] = parts;
      objects.push_back (o);
    }
    root["objects"] = objects;
    json sqs = json::array ();
    for (std::size_t s = 0; s < scene.superquadrics.size (); ++s)
      sqs.push_back (partJson (scan_labels::superquadric (s)));
    root["superquadrics"] = sqs;
    json boxes = json::array ();
    for (std::size_t b = 0; b < scene.boxes.size (); ++b)
    {
      const SceneBox &box = scene.boxes[b];
      const std::uint32_t label = scan_labels::box (b);
      const auto it = by_label.find (label);
      boxes.push_back ({{"label", label},
                        {"support", it == by_label.end () ? 0u : result.parts[it->second].support},
                        {"size", vec (box.half_extents)},
                        {"t", vec (box.pose.translation ())},
                        {"euler_zyz_deg", vec (eulerZYZFromRotation (box.pose.linear ()) * kRadToDeg)}});
    }
    root["boxes"] = boxes;
    return root.dump (2) + "\n";
  }
  catch (const std::exception &)
  {
    return std::string ("{\"error\": \"") + "cannot serialise the ground truth\"}\n";
  }
}

} // namespace superquadric
} // namespace pcl
