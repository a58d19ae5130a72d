/*
 * pcl_sq_correspondence_grouping: the baseline of PCL's correspondence-grouping tutorial ("3D Object Recognition
 * based on Correspondence Grouping", geometric-consistency variant) with PCL's own classes: normals
 * (NormalEstimationOMP, k neighbours), keypoints (UniformSampling), SHOT352 descriptors (SHOTEstimationOMP),
 * nearest-descriptor matching (KdTreeFLANN), GeometricConsistencyGrouping. Writes the instances' poses as JSON.
 */
#include "option_table.h"
#include "tool_common.h"

#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include <pcl/common/time.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/correspondence.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/features/shot_omp.h>
#include <pcl/filters/uniform_sampling.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/recognition/cg/geometric_consistency.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

using namespace pcl::console;
namespace sq = pcl::superquadric;
using nlohmann::json;

namespace
{
const char *const kTool = "pcl_sq_correspondence_grouping";

/** The tutorial's parameters (its defaults, in the clouds' units: metres for the tutorial's files). */
struct Parameters
{
  int normal_k {10};
  double model_ss {0.01};
  double scene_ss {0.03};
  double descr_rad {0.02};
  double max_descr_dist2 {0.25};
  double cg_size {0.01};
  double cg_thresh {5.0};
  int threads {0}; // 0 = OpenMP's default
};

using Point = pcl::PointXYZ;
using Cloud = pcl::PointCloud<Point>;

bool
loadXYZ (const std::string &path, Cloud::Ptr &cloud)
{
  pcl_sq_tools::LoadedCloud loaded;
  if (!pcl_sq_tools::loadCloud (path, loaded))
    return false;
  cloud.reset (new Cloud);
  pcl::fromPCLPointCloud2 (loaded.blob, *cloud);
  // NaN points (an organized scene's holes): the normal estimation and the samplers skip them only when the
  // cloud says it is not dense.
  cloud->is_dense = true;
  for (const Point &p : *cloud)
    if (!pcl::isFinite (p))
    {
      cloud->is_dense = false;
      break;
    }
  return true;
}

json
toJsonMatrix (const Eigen::Matrix4f &m)
{
  json rows = json::array ();
  for (int r = 0; r < 4; ++r)
    rows.push_back ({m (r, 0), m (r, 1), m (r, 2), m (r, 3)});
  return rows;
}

json
toJsonVector (const Eigen::Vector3d &v)
{
  return json::array ({v.x (), v.y (), v.z ()});
}
} // namespace

int
main (int argc, char **argv)
{
  std::string out_path, model_sq_path;
  Parameters p;
  const pcl_sq_tools::OptionTable::Above positive {0.0};
  pcl_sq_tools::OptionTable table (
      kTool,
      "PCL's correspondence-grouping tutorial pipeline (SHOT descriptors + geometric consistency) as a\n"
      "baseline: find instances of a model cloud in a scene cloud.\n\n"
      "Usage: pcl_sq_correspondence_grouping model.pcd scene.pcd -o poses.json [options]\n"
      "  poses.json: {\"model_points\", \"scene_points\", \"model_keypoints\", \"scene_keypoints\",\n"
      "  \"correspondences\", \"parameters\", \"timings_ms\": {stage: ms}, \"instances\": [{\"correspondences\",\n"
      "  \"pose\": 4x4 row-major model-to-scene, \"parts\": [{\"a\", \"e\", \"t\", \"euler_zyz\" (radians),\n"
      "  \"main_axis\"}]}]}, largest first.\n");
  table.section ("Options (defaults are the tutorial's, in the clouds' units):");
  table.add ("-o", "F.json", out_path, "output (required): instances with their model-to-scene poses");
  table.add ("-normal_k", "K", p.normal_k, "neighbours of the normal estimation", 3, 1000);
  table.add ("-model_ss", "R", p.model_ss, "uniform-sampling radius of the model keypoints", positive);
  table.add ("-scene_ss", "R", p.scene_ss, "uniform-sampling radius of the scene keypoints", positive);
  table.add ("-descr_rad", "R", p.descr_rad, "SHOT support radius", positive);
  table.add ("-max_descr_dist2", "D", p.max_descr_dist2, "squared SHOT distance below which a match is kept", positive);
  table.add ("-cg_size", "S", p.cg_size, "geometric-consistency size (consensus set resolution)", positive);
  table.add ("-cg_thresh", "N", p.cg_thresh, "least correspondences of an instance (a pose needs three)", 3.0);
  table.add ("-threads", "N", p.threads, "OpenMP threads of normals and SHOT, 0 = all", 0, 1024);
  table.add ("-model_sq", "F.pcd", model_sq_path,
             "superquadrics in the model's frame (pcl_sq_fit of model.pcd), listed per instance, posed")
      .showDefault ("-model_sq", "none");
  if (const int status = table.handleHelp (argc, argv); status >= 0)
    return status;
  std::vector<std::string> pcds;
  if (!table.parse (argc, argv, pcds))
    return 1;
  if (out_path.empty ())
    return pcl_sq_tools::fail (kTool, "missing -o poses.json (see -h)");
  if (pcds.size () != 2 || !pcl_sq_tools::hasExtension (pcds[0], ".pcd") ||
      !pcl_sq_tools::hasExtension (pcds[1], ".pcd"))
    return pcl_sq_tools::fail (kTool, "expected two .pcd files: model.pcd scene.pcd (see -h)");
  std::vector<std::string> inputs = pcds;
  if (!model_sq_path.empty ())
    inputs.push_back (model_sq_path);
  if (!pcl_sq_tools::checkNotOverwritingInputs (out_path, inputs))
    return 1;

  json timings = json::object ();
  pcl_sq_tools::Stage loading ("Loading", pcds[0] + " and " + pcds[1]);
  const double t_load = pcl::getTime ();
  Cloud::Ptr model, scene;
  if (!loadXYZ (pcds[0], model) || !loadXYZ (pcds[1], scene))
    return 1;
  std::vector<sq::SuperquadricPart> model_parts;
  if (!model_sq_path.empty ())
  {
    std::string error;
    if (!sq::loadSuperquadricPCD (model_sq_path, model_parts, error))
      return pcl_sq_tools::fail (kTool, error);
  }
  timings["loading"] = (pcl::getTime () - t_load) * 1000.0;
  loading.done (std::to_string (model->size ()) + " model points, " + std::to_string (scene->size ()) +
                " scene points");
  const double t_start = pcl::getTime ();

  // Normals (k nearest neighbours), as in the tutorial.
  pcl_sq_tools::Stage normals_stage ("Estimating normals");
  double t = pcl::getTime ();
  pcl::PointCloud<pcl::Normal>::Ptr model_normals (new pcl::PointCloud<pcl::Normal>);
  pcl::PointCloud<pcl::Normal>::Ptr scene_normals (new pcl::PointCloud<pcl::Normal>);
  {
    pcl::NormalEstimationOMP<Point, pcl::Normal> ne (static_cast<unsigned int> (p.threads));
    ne.setKSearch (p.normal_k);
    ne.setInputCloud (model);
    ne.compute (*model_normals);
    ne.setInputCloud (scene);
    ne.compute (*scene_normals);
  }
  timings["normals"] = (pcl::getTime () - t) * 1000.0;
  normals_stage.done ();

  // Keypoints: uniform sampling of each cloud.
  pcl_sq_tools::Stage sampling ("Sampling keypoints");
  t = pcl::getTime ();
  Cloud::Ptr model_keypoints (new Cloud), scene_keypoints (new Cloud);
  {
    pcl::UniformSampling<Point> us;
    us.setInputCloud (model);
    us.setRadiusSearch (p.model_ss);
    us.filter (*model_keypoints);
    us.setInputCloud (scene);
    us.setRadiusSearch (p.scene_ss);
    us.filter (*scene_keypoints);
  }
  timings["keypoints"] = (pcl::getTime () - t) * 1000.0;
  sampling.done (std::to_string (model_keypoints->size ()) + " model, " + std::to_string (scene_keypoints->size ()) +
                 " scene keypoints");
  if (model_keypoints->empty () || scene_keypoints->empty ())
    return pcl_sq_tools::fail (kTool, "no keypoints (are the sampling radii in the clouds' units?)");

  // SHOT descriptors at the keypoints, over the full clouds.
  pcl_sq_tools::Stage describing ("Computing SHOT descriptors");
  t = pcl::getTime ();
  pcl::PointCloud<pcl::SHOT352>::Ptr model_descriptors (new pcl::PointCloud<pcl::SHOT352>);
  pcl::PointCloud<pcl::SHOT352>::Ptr scene_descriptors (new pcl::PointCloud<pcl::SHOT352>);
  {
    pcl::SHOTEstimationOMP<Point, pcl::Normal, pcl::SHOT352> shot (static_cast<unsigned int> (p.threads));
    shot.setRadiusSearch (p.descr_rad);
    shot.setInputCloud (model_keypoints);
    shot.setInputNormals (model_normals);
    shot.setSearchSurface (model);
    shot.compute (*model_descriptors);
    shot.setInputCloud (scene_keypoints);
    shot.setInputNormals (scene_normals);
    shot.setSearchSurface (scene);
    shot.compute (*scene_descriptors);
  }
  timings["descriptors"] = (pcl::getTime () - t) * 1000.0;
  describing.done ();

  // Each scene descriptor to its nearest model descriptor; kept below the squared distance.
  pcl_sq_tools::Stage matching ("Matching descriptors");
  t = pcl::getTime ();
  pcl::CorrespondencesPtr correspondences (new pcl::Correspondences);
  {
    // Descriptors that SHOT could not compute (NaN) stay out of the tree and are never queried.
    pcl::PointCloud<pcl::SHOT352>::Ptr valid_model (new pcl::PointCloud<pcl::SHOT352>);
    std::vector<int> valid_index;
    for (std::size_t i = 0; i < model_descriptors->size (); ++i)
      if (std::isfinite ((*model_descriptors)[i].descriptor[0]))
      {
        valid_model->push_back ((*model_descriptors)[i]);
        valid_index.push_back (static_cast<int> (i));
      }
    if (valid_model->empty ())
      return pcl_sq_tools::fail (kTool, "no valid model descriptor (is -descr_rad in the clouds' units?)");
    pcl::KdTreeFLANN<pcl::SHOT352> tree;
    tree.setInputCloud (valid_model);
    pcl::Indices index (1);
    std::vector<float> distance2 (1);
    for (std::size_t i = 0; i < scene_descriptors->size (); ++i)
    {
      if (!std::isfinite ((*scene_descriptors)[i].descriptor[0]))
        continue;
      if (tree.nearestKSearch ((*scene_descriptors)[i], 1, index, distance2) == 1 &&
          distance2[0] < static_cast<float> (p.max_descr_dist2))
        correspondences->emplace_back (valid_index[static_cast<std::size_t> (index[0])], static_cast<int> (i),
                                       distance2[0]);
    }
  }
  timings["matching"] = (pcl::getTime () - t) * 1000.0;
  matching.done (std::to_string (correspondences->size ()) + " correspondences");

  // Geometric consistency grouping of the correspondences into instances.
  pcl_sq_tools::Stage grouping ("Grouping (geometric consistency)");
  t = pcl::getTime ();
  std::vector<Eigen::Matrix4f, Eigen::aligned_allocator<Eigen::Matrix4f>> poses;
  std::vector<pcl::Correspondences> clusters;
  {
    pcl::GeometricConsistencyGrouping<Point, Point> gc;
    gc.setGCSize (p.cg_size);
    gc.setGCThreshold (p.cg_thresh);
    gc.setInputCloud (model_keypoints);
    gc.setSceneCloud (scene_keypoints);
    gc.setModelSceneCorrespondences (correspondences);
    gc.recognize (poses, clusters);
  }
  timings["grouping"] = (pcl::getTime () - t) * 1000.0;
  timings["total_without_loading"] = (pcl::getTime () - t_start) * 1000.0;
  grouping.done (std::to_string (poses.size ()) + " instance(s)");

  // Largest consensus first (ties keep PCL's order).
  std::vector<std::size_t> order (poses.size ());
  for (std::size_t i = 0; i < order.size (); ++i)
    order[i] = i;
  std::stable_sort (order.begin (), order.end (),
                    [&clusters] (std::size_t a, std::size_t b) { return clusters[a].size () > clusters[b].size (); });
  json instances = json::array ();
  for (const std::size_t i : order)
  {
    const Eigen::Matrix4f &m = poses[i];
    json instance {{"correspondences", clusters[i].size ()}, {"pose", toJsonMatrix (m)}, {"parts", json::array ()}};
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity ();
    pose.matrix () = m.cast<double> ();
    // GC's pose comes from an SVD estimate: re-orthonormalise before composing rotations.
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd (pose.linear (), Eigen::ComputeFullU | Eigen::ComputeFullV);
    pose.linear () = svd.matrixU () * svd.matrixV ().transpose ();
    for (const sq::SuperquadricPart &part : model_parts)
    {
      sq::Superquadric s = part.model;
      s.setPose (pose * part.model.getPose ());
      instance["parts"].push_back ({{"a", toJsonVector (s.getSize ())},
                                    {"e", json::array ({s.getEpsilon1 (), s.getEpsilon2 ()})},
                                    {"t", toJsonVector (s.getTranslation ())},
                                    {"euler_zyz", toJsonVector (s.getEulerZYZ ())},
                                    {"main_axis", toJsonVector (s.minimalInertiaAxis ())}});
    }
    instances.push_back (instance);
    print_info ("  instance: %zu correspondences, t = (%.4f, %.4f, %.4f)\n", clusters[i].size (), m (0, 3), m (1, 3),
                m (2, 3));
  }
  const json out {{"model_points", model->size ()},
                  {"scene_points", scene->size ()},
                  {"model_keypoints", model_keypoints->size ()},
                  {"scene_keypoints", scene_keypoints->size ()},
                  {"correspondences", correspondences->size ()},
                  {"parameters",
                   {{"normal_k", p.normal_k},
                    {"model_ss", p.model_ss},
                    {"scene_ss", p.scene_ss},
                    {"descr_rad", p.descr_rad},
                    {"max_descr_dist2", p.max_descr_dist2},
                    {"cg_size", p.cg_size},
                    {"cg_thresh", p.cg_thresh}}},
                  {"timings_ms", timings},
                  {"instances", instances}};

  pcl_sq_tools::Stage saving ("Saving", out_path);
  std::string error;
  if (!sq::writeTextFileAtomically (out_path, out.dump (2) + "\n", error))
    return pcl_sq_tools::fail (kTool, error);
  saving.done ();
  return 0;
}
