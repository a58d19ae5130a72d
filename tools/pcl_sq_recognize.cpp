/*
 * pcl_sq_recognize: part-level recognition of object models in a superquadric scene description (or a range image,
 * segmented first) with interpretation trees and verification (Krivic & Solina 2004).
 */
#include "depth_prior_options.h"
#include "sensor_preset.h"
#include "tool_common.h"

#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/recognition/interpretation_tree_recognition.h>
#include <pcl/superquadric/common/object_model.h>
#include <pcl/superquadric/recognition/recognition_io.h>
#include <pcl/superquadric/io/superquadric_io.h>
#include <pcl/superquadric/segmentation/superquadric_segmentation.h>
#include <pcl/superquadric/common/surface_sampling.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <cmath>
#include <cstdlib>
#include <set>

using namespace pcl::console;
namespace sq = pcl::superquadric;

namespace
{
const char *const kTool = "pcl_sq_recognize";

void
printHelp (const char *name)
{
  const sq::SearchOptions s;
  const sq::VerificationOptions v;
  print_info ("Recognise part-level object models (interpretation trees with verification, Krivic & Solina 2004).\n\n"
              "Usage: %s scene.pcd model.json [more_models.json ...] -o detections.json [options]\n\n", name);
  print_info ("  scene.pcd: a superquadric set (PointSuperquadric fields: x y z a1 a2 a3 e1 e2 phi theta psi label\n"
              "             ...), or a raw organized range image, which is segmented first (recover-and-select,\n"
              "             as pcl_sq_segment; -threshold and -smooth as there).\n"
              "  model.json: object models (docs/object_model_format.md); scene and models in the same units.\n"
              "  detections.json: {\"detections\": [{\"model\", \"score\", \"real_matches\", \"matches\": [{\"model_part\",\n"
              "             \"scene_part\": label or null}], \"pose\": 4x4 row-major, \"parts\": [{\"model_part\", \"a\", \"e\",\n"
              "             \"t\", \"euler_zyz\" (radians), \"error\"}]}]}\n\n");
  print_info ("Options:\n");
  print_info ("  -o F.json          output detections (required)\n");
  print_info ("  -cloud L.pcd       labelled range image (x y z label; labels = the scene parts' labels) for the\n"
              "                     verification refit; without it (and for a superquadric scene) verification uses\n"
              "                     points on each scene superquadric's own surface\n");
  print_info ("  -render F.png      snapshot of the scene points with the recognised model parts (pcl_sq_render)\n");
  print_info ("  -render_steps 0|1  1 = with -render F.png also F.parts.png (the scene's parts) and F.selected.png\n"
              "                     (the scene parts the detections matched), framed like F.png: the panels of\n"
              "                     the paper's Figs. 9-11                                     (default: 0)\n");
  print_info ("  -max_detections N  largest number of detections                        (default: 16)\n");
  print_info ("  -paper_order 0|1   1 = scene order and verification at the leaves only (Algorithm 1); 0 = best\n"
              "                     first, object-size bound, interleaved structural checks   (default: 0)\n");
  print_info ("  -tolerance F       configuration check: centre offset <= F x the part's largest semi-axis\n"
              "                                                                         (default: %g)\n",
              v.centre_tolerance_factor);
  print_info ("  -free_space F      with a range image (-cloud, or a raw scan): a matched part fails when more\n"
              "                     than this fraction of its visible surface lies where the sensor saw\n"
              "                     through it (the scan's VIEWPOINT is the sensor); 1 = off  (default: %g)\n",
              v.max_free_space_fraction);
  print_info ("  -object_free_space F  with a range image: an interpretation fails when more than this\n"
              "                     fraction of the visible surface of all its judged parts together lies\n"
              "                     where the sensor saw through it; 1 = off             (default: %g)\n",
              v.max_object_free_space_fraction);
  print_info ("  -unseen_free_space F  with a range image: an interpretation fails when a wildcard (an unmatched\n"
              "                     part) hanging from a matched part has more than this fraction of its\n"
              "                     visible surface where the sensor saw through it wherever it could hang\n"
              "                     (a missing head where the sensor saw the table); 1 = off (default: %g)\n",
              v.max_unseen_free_space_fraction);
  print_info ("  -open_joint N      with a range image and a model with P_c: a matched joint whose regions do\n"
              "                     not touch is open when N or more samples of the bridge between them lie\n"
              "                     where the sensor saw through; a child across an open joint does not count\n"
              "                     towards P_c; 0 = off   (default: the model's verification.open_joint_samples,\n"
              "                     0 if it has none; figurine_segmented.json: 3)\n");
  print_info ("  -score_margin M    an interpretation scoring below P - M fails (score: real matches minus\n"
              "                     their mean normalised refit error, error / E or pole displacement / D_i;\n"
              "                     P: the model's size threshold); [0, 1], 1 = off   (default: the\n"
              "                     model's verification.score_margin, 1 if it has none; figurine_segmented.json:\n"
              "                     0.5)\n");
  print_info ("  -up_angle A        for a model with an up axis (verification.up_axis): an interpretation\n"
              "                     fails when that axis is tilted more than A degrees from the normal of the\n"
              "                     scene's support plane (its largest plane part, the table); [0, 180],\n"
              "                     180 = off   (default: the model's verification.max_up_angle_deg;\n"
              "                     figurine_segmented.json's is learned)\n");
  print_info ("  -group_parts R     with a range image (-cloud, or a raw scan): also match touching scene parts\n"
              "                     (up to %d) that one superquadric fits with at most R x their own models'\n"
              "                     RMS distance, as one part (a part the segmentation split); its match\n"
              "                     lists every member (\"scene_parts\"); 0 = off             (default: %g)\n",
              sq::PartGroupingOptions ().max_members, sq::PartGroupingOptions ().max_rms_ratio);
  print_info ("  -group_fold A      parts whose surface folds inward by more than A degrees across their\n"
              "                     boundary (two solids meeting, as a limb meets the torso) are never\n"
              "                     grouped; 180 = no check                                   (default: %g)\n",
              sq::PartGroupingOptions ().max_concave_fold_deg);
  print_info ("  -group_convex A    parts whose surface folds outward by more than A degrees across their\n"
              "                     boundary (a ridge: two faces of a box, not a smooth part cut in two)\n"
              "                     are never grouped; 180 = no check                         (default: %g)\n",
              sq::PartGroupingOptions ().max_convex_fold_deg);
  print_info ("  -threshold D       raw range image: the segmentation's distance threshold, 0 = estimate\n"
              "                     (pcl_sq_segment -threshold)                                (default: 0)\n");
  print_info ("  -smooth R          raw range image: smooth quantised depth first, radius R pixels, 0 = off\n"
              "                     (pcl_sq_segment -smooth; people at Kinect range: 3)        (default: 0)\n");
  print_info ("  raw range image, as pcl_sq_segment:\n");
  pcl_sq_tools::printSensorPresetHelp ();
  pcl_sq_tools::printDepthPriorHelp ();
  print_info ("  -trace             print every verified or rejected interpretation to stderr\n");
  print_info ("  -trace_all         as -trace, and also every inconsistent match with the constraint it\n"
              "                     fails and every structural prune (long: for diagnosing a miss)\n");
  print_info ("  -h                 this help\n");
  (void) s;
}

bool
isSuperquadricSet (const pcl::PCLPointCloud2 &blob)
{
  for (const char *f : {"a1", "a2", "a3", "e1", "e2", "phi", "theta", "psi", "label"})
    if (!pcl_sq_tools::hasField (blob, f))
      return false;
  return true;
}


/** A temporary directory removed on destruction. */
struct TempDir
{
  std::string path;
  TempDir ()
  {
    char name[] = "/tmp/pcl_sq_recognize.XXXXXX";
    if (::mkdtemp (name))
      path = name;
  }
  ~TempDir ()
  {
    if (!path.empty ())
    {
      for (const char *f : {"/cloud.pcd", "/parts.pcd"})
        ::unlink ((path + f).c_str ());
      ::rmdir (path.c_str ());
    }
  }
};
} // namespace

int
main (int argc, char **argv)
{
  if (const int status = pcl_sq_tools::handleHelp (argc, argv, printHelp); status >= 0)
    return status;
  std::string out_path, cloud_path, render_path;
  parse_argument (argc, argv, "-o", out_path);
  parse_argument (argc, argv, "-cloud", cloud_path);
  parse_argument (argc, argv, "-render", render_path);
  double max_detections = 16, paper_order = 0, group_parts = sq::PartGroupingOptions ().max_rms_ratio;
  double group_fold = sq::PartGroupingOptions ().max_concave_fold_deg;
  double group_convex = sq::PartGroupingOptions ().max_convex_fold_deg;
  const bool group_parts_given = find_argument (argc, argv, "-group_parts") >= 0;
  sq::VerificationOptions verification;
  pcl_sq_tools::SensorPreset sensor;
  if (!pcl_sq_tools::parseSensorPreset (argc, argv, kTool, sensor))
    return 1;
  double segment_threshold = sensor.threshold, smooth = sensor.smooth;
  double score_margin = 1.0; // -score_margin: overrides the models' own when given
  double open_joint = 0.0; // -open_joint: overrides the models' own when given
  double up_angle = 180.0; // -up_angle: overrides the models' own when given
  double render_steps = 0;
  if (!pcl_sq_tools::parseOption (argc, argv, "-max_detections", max_detections) ||
      !pcl_sq_tools::parseOption (argc, argv, "-paper_order", paper_order) ||
      !pcl_sq_tools::parseOption (argc, argv, "-tolerance", verification.centre_tolerance_factor) ||
      !pcl_sq_tools::parseOption (argc, argv, "-free_space", verification.max_free_space_fraction) ||
      !pcl_sq_tools::parseOption (argc, argv, "-object_free_space", verification.max_object_free_space_fraction) ||
      !pcl_sq_tools::parseOption (argc, argv, "-unseen_free_space", verification.max_unseen_free_space_fraction) ||
      !pcl_sq_tools::parseOption (argc, argv, "-score_margin", score_margin) ||
      !pcl_sq_tools::parseOption (argc, argv, "-open_joint", open_joint) ||
      !pcl_sq_tools::parseOption (argc, argv, "-up_angle", up_angle) ||
      !pcl_sq_tools::parseOption (argc, argv, "-render_steps", render_steps) ||
      !pcl_sq_tools::parseOption (argc, argv, "-group_parts", group_parts) ||
      !pcl_sq_tools::parseOption (argc, argv, "-group_fold", group_fold) ||
      !pcl_sq_tools::parseOption (argc, argv, "-group_convex", group_convex) ||
      !pcl_sq_tools::parseOption (argc, argv, "-threshold", segment_threshold) ||
      !pcl_sq_tools::parseOption (argc, argv, "-smooth", smooth))
    return 1;
  const bool trace_all = find_switch (argc, argv, "-trace_all");
  const bool trace = trace_all || find_switch (argc, argv, "-trace");
  if (out_path.empty ())
    return pcl_sq_tools::fail (kTool, "missing -o detections.json (see -h)");
  if (!(max_detections >= 1 && max_detections <= 100000) || std::floor (max_detections) != max_detections)
    return pcl_sq_tools::fail (kTool, "-max_detections must be an integer in [1, 100000]");
  if (paper_order != 0 && paper_order != 1)
    return pcl_sq_tools::fail (kTool, "-paper_order must be 0 or 1");
  if (!(verification.centre_tolerance_factor > 0) || !std::isfinite (verification.centre_tolerance_factor))
    return pcl_sq_tools::fail (kTool, "-tolerance must be a positive number");
  if (!(verification.max_free_space_fraction >= 0) || !std::isfinite (verification.max_free_space_fraction))
    return pcl_sq_tools::fail (kTool, "-free_space must be a number >= 0 (1 or more: no free-space check)");
  if (!(verification.max_object_free_space_fraction >= 0) || !std::isfinite (verification.max_object_free_space_fraction))
    return pcl_sq_tools::fail (kTool, "-object_free_space must be a number >= 0 (1 or more: no object check)");
  if (!(verification.max_unseen_free_space_fraction >= 0) || !std::isfinite (verification.max_unseen_free_space_fraction))
    return pcl_sq_tools::fail (kTool, "-unseen_free_space must be a number >= 0 (1 or more: no unseen-part check)");
  if (find_argument (argc, argv, "-open_joint") >= 0)
  {
    if (!(open_joint >= 0 && open_joint <= 1000) || std::floor (open_joint) != open_joint)
      return pcl_sq_tools::fail (kTool, "-open_joint must be an integer in [0, 1000] (0: no open-joint check)");
    verification.open_joint_samples = static_cast<int> (open_joint);
  }
  if (find_argument (argc, argv, "-score_margin") >= 0)
  {
    if (!(score_margin >= 0 && score_margin <= 1))
      return pcl_sq_tools::fail (kTool, "-score_margin must be a number in [0, 1] (1: no score threshold)");
    verification.score_margin = score_margin;
  }
  if (find_argument (argc, argv, "-up_angle") >= 0)
  {
    if (!(up_angle >= 0 && up_angle <= 180))
      return pcl_sq_tools::fail (kTool, "-up_angle must be an angle in [0, 180] degrees (180: no up-axis check)");
    verification.max_up_angle = up_angle * M_PI / 180.0;
  }
  if (render_steps != 0 && render_steps != 1)
    return pcl_sq_tools::fail (kTool, "-render_steps must be 0 or 1");
  if (render_steps == 1 && render_path.empty ())
    return pcl_sq_tools::fail (kTool, "-render_steps 1 needs -render F.png");
  // The step panels beside F.png: F.parts.png and F.selected.png.
  const std::string render_base =
      render_path.size () > 4 && render_path.compare (render_path.size () - 4, 4, ".png") == 0
          ? render_path.substr (0, render_path.size () - 4)
          : render_path;
  std::vector<std::string> render_outputs;
  if (!render_path.empty ())
    render_outputs.push_back (render_path);
  if (render_steps == 1)
  {
    render_outputs.push_back (render_base + ".parts.png");
    render_outputs.push_back (render_base + ".selected.png");
  }
  if (!(group_parts >= 0 && group_parts <= 100))
    return pcl_sq_tools::fail (kTool, "-group_parts must be an RMS ratio in (0, 100], or 0 (off)");
  if (!(group_fold >= 0 && group_fold <= 180))
    return pcl_sq_tools::fail (kTool, "-group_fold must be an angle in [0, 180] degrees (180 = no check)");
  if (!(group_convex >= 0 && group_convex <= 180))
    return pcl_sq_tools::fail (kTool, "-group_convex must be an angle in [0, 180] degrees (180 = no check)");
  if (!(segment_threshold >= 0) || !std::isfinite (segment_threshold))
    return pcl_sq_tools::fail (kTool, "-threshold must be a non-negative number (0 = estimate)");
  if (!(smooth >= 0 && smooth <= 50) || std::floor (smooth) != smooth)
    return pcl_sq_tools::fail (kTool, "-smooth must be a radius in [0, 50] pixels (0 = off)");
  pcl_sq_tools::DepthPriorOptions depth_prior;
  if (!pcl_sq_tools::parseDepthPriorOptions (argc, argv, kTool, depth_prior))
    return 1;

  // Positional arguments: the scene (.pcd, not an option's value) and the models (.json).
  std::vector<std::string> pcds, models;
  std::string unexpected;
  if (!pcl_sq_tools::splitPositional (argc, argv, {"-o", "-cloud", "-render", "-max_detections", "-paper_order", "-tolerance",
                                                   "-free_space", "-object_free_space", "-unseen_free_space", "-score_margin", "-open_joint", "-up_angle", "-render_steps", "-group_parts", "-group_fold", "-group_convex", "-threshold", "-smooth",
                                                   "-depth_prior", "-depth_ratio",
                                                   "-sensor"},
                                      {"-trace", "-trace_all"}, pcds, models, unexpected))
    return pcl_sq_tools::fail (kTool, "unexpected argument '" + unexpected + "' (see -h)");
  if (pcds.size () != 1)
    return pcl_sq_tools::fail (kTool, "expected one scene .pcd file (see -h)");
  if (models.empty ())
    return pcl_sq_tools::fail (kTool, "expected at least one model .json file (see -h)");
  const std::string &scene_path = pcds[0];
  std::vector<std::string> inputs = models;
  inputs.push_back (scene_path);
  if (!cloud_path.empty ())
    inputs.push_back (cloud_path);
  if (!pcl_sq_tools::checkNotOverwritingInputs (out_path, inputs))
    return 1;
  for (const std::string &png : render_outputs)
    if (!pcl_sq_tools::checkNotOverwritingInputs (png, inputs))
      return 1;

  pcl_sq_tools::Stage loading_models ("Loading", std::to_string (models.size ()) + " model(s)");
  std::vector<sq::ObjectModel> object_models;
  for (const std::string &path : models)
  {
    sq::ObjectModel model;
    std::string error;
    if (!sq::loadObjectModel (path, model, error))
      return pcl_sq_tools::fail (kTool, error);
    object_models.push_back (model);
  }
  loading_models.done ();

  pcl_sq_tools::Stage loading ("Loading", scene_path);
  pcl_sq_tools::LoadedCloud loaded;
  if (!pcl_sq_tools::loadCloud (scene_path, loaded, /*allow_empty=*/ true))
    return 1;
  std::vector<sq::SuperquadricPart> parts;
  pcl::PointCloud<pcl::PointXYZL>::Ptr labelled;
  const bool superquadric_scene = isSuperquadricSet (loaded.blob);
  if (superquadric_scene)
  {
    std::string error;
    if (!sq::loadSuperquadricPCD (scene_path, parts, error))
      return pcl_sq_tools::fail (kTool, error);
    loading.done (std::to_string (parts.size ()) + " scene parts");
    if (segment_threshold > 0 || smooth > 0 || depth_prior.given || sensor.given)
      print_warn ("Note: -sensor, -threshold, -smooth, -depth_prior and -depth_ratio apply to a "
                  "raw range image only; the scene "
                  "is a superquadric set.\n");
  }
  else
  {
    // Only a superquadric set may be empty (PCL 1.13's fromPCLPointCloud2 also indexes element 0 of an empty cloud).
    if (loaded.blob.data.empty ())
      return pcl_sq_tools::fail (kTool, "'" + scene_path + "' has no points and is not a superquadric set");
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
    pcl::fromPCLPointCloud2 (loaded.blob, *cloud);
    loading.done (std::to_string (loaded.blob.width) + "x" + std::to_string (loaded.blob.height) +
                  " range image");
    if (cloud->empty () || !cloud->isOrganized ())
      return pcl_sq_tools::fail (kTool, "'" + scene_path + "' is neither a superquadric set nor an organized range "
                                        "image (WIDTH x HEIGHT, NaN where nothing was seen)");
    pcl_sq_tools::Stage segmenting ("Segmenting", "(recover-and-select)");
    cloud->sensor_origin_ = loaded.origin; // the depth (quantisation detection) is along the sensor's z axis
    cloud->sensor_orientation_ = loaded.orientation;
    sq::SuperquadricSegmentation<pcl::PointXYZ> segmentation;
    segmentation.setFamilies (pcl_sq_tools::segmentationFamilies (depth_prior));
    segmentation.setInputCloud (cloud);
    segmentation.setDistanceThreshold (segment_threshold);
    segmentation.setSmoothingRadius (static_cast<int> (smooth));
    std::vector<pcl::PointIndices> clusters;
    if (!segmentation.segment (clusters, parts))
      return pcl_sq_tools::fail (kTool, "segmentation failed (see the message above)");
    labelled.reset (new pcl::PointCloud<pcl::PointXYZL>);
    labelled->width = cloud->width;
    labelled->height = cloud->height;
    labelled->resize (cloud->size ());
    labelled->sensor_origin_ = cloud->sensor_origin_;
    labelled->sensor_orientation_ = cloud->sensor_orientation_;
    const auto &labels = segmentation.getLabels ();
    for (std::size_t i = 0; i < cloud->size (); ++i)
    {
      (*labelled)[i].x = (*cloud)[i].x;
      (*labelled)[i].y = (*cloud)[i].y;
      (*labelled)[i].z = (*cloud)[i].z;
      (*labelled)[i].label = i < labels.size () ? labels[i] : 0;
    }
    segmenting.done (std::to_string (parts.size ()) + " parts, threshold " +
                     std::to_string (segmentation.getUsedDistanceThreshold ()) +
                     (segmentation.getSmoothedPointCount () > 0
                          ? ", smoothed " + std::to_string (segmentation.getSmoothedPointCount ()) + " points"
                          : std::string ()));
  }
  if (!cloud_path.empty ())
  {
    pcl_sq_tools::Stage loading_cloud ("Loading", cloud_path);
    pcl_sq_tools::LoadedCloud c;
    if (!pcl_sq_tools::loadCloud (cloud_path, c))
      return 1;
    if (!pcl_sq_tools::hasField (c.blob, "label"))
      return pcl_sq_tools::fail (kTool, "'" + cloud_path + "' has no 'label' field");
    labelled.reset (new pcl::PointCloud<pcl::PointXYZL>);
    pcl::fromPCLPointCloud2 (c.blob, *labelled);
    // The sensor pose (VIEWPOINT) places the rays of the free-space check.
    labelled->sensor_origin_ = c.origin;
    labelled->sensor_orientation_ = c.orientation;
    loading_cloud.done (std::to_string (labelled->size ()) + " points");
  }
  if (parts.empty ())
    print_warn ("[%s] Warning: the scene has no parts: no detections.\n", kTool);

  pcl_sq_tools::Stage recognizing ("Recognizing");
  sq::InterpretationTreeRecognition recognition;
  recognition.setObjectModels (object_models);
  recognition.setSceneParts (parts);
  if (labelled)
    recognition.setInputCloud (labelled);
  sq::SearchOptions search;
  search.trace_inconsistent = trace_all;
  if (paper_order == 1)
  {
    search.best_first = false;
    search.bound_by_object_size = false;
    search.interleave_verification = false;
  }
  recognition.setSearchOptions (search);
  recognition.setVerificationOptions (verification);
  recognition.setMaxDetections (static_cast<int> (max_detections));
  // On by default with a range image; asked for without one, the library says why there are no groups.
  if (group_parts > 0 && (labelled || group_parts_given))
  {
    sq::PartGroupingOptions grouping;
    grouping.max_rms_ratio = group_parts;
    grouping.max_concave_fold_deg = group_fold;
    grouping.max_convex_fold_deg = group_convex;
    recognition.setPartGrouping (true);
    recognition.setPartGroupingOptions (grouping);
  }
  if (trace)
    recognition.setTraceCallback ([trace_all] (const sq::SearchTraceEntry &e) {
      if (!trace_all && (e.event == sq::SearchEvent::INCONSISTENT || e.event == sq::SearchEvent::PRUNED_STRUCTURE))
        return;
      std::string labels;
      for (const auto l : e.labels)
        labels += (labels.empty () ? "" : ",") + (l < 0 ? std::string ("#") : std::to_string (l));
      std::string reason = e.reason;
      if (e.event == sq::SearchEvent::VERIFIED)
      {
        char score[48];
        std::snprintf (score, sizeof (score), "score %.4f", e.score);
        reason = score + (reason.empty () ? std::string () : " " + reason);
      }
      std::fprintf (stderr, "  %s (%s) %s [%s] %s\n", e.model.c_str (), labels.c_str (), sq::toString (e.event),
                    sq::toString (e.stage), reason.c_str ());
    });
  std::vector<sq::RecognitionHypothesis> detections;
  if (!recognition.recognize (detections))
    return pcl_sq_tools::fail (kTool, "recognition failed (see the message above)");
  recognizing.done (std::to_string (detections.size ()) + " detection(s), " +
                    std::to_string (recognition.getNodesExpanded ()) + " nodes, " +
                    std::to_string (recognition.getVerifications ()) + " verifications" +
                    (recognition.getPartGrouping () ? ", " + std::to_string (recognition.getPartGroups ().size ()) + " part groups"
                                     : std::string ()));
  if (Eigen::Vector3d up; recognition.foundSupport (up))
    print_info ("  support plane normal (%.3f, %.3f, %.3f): the models' up axes are checked against it\n", up.x (), up.y (),
                up.z ());
  for (const auto &h : detections)
  {
    std::string matches;
    for (const auto &m : h.matches)
    {
      std::string labels;
      for (const auto l : m.scene_labels)
        labels += (labels.empty () ? "" : "+") + std::to_string (l);
      matches += " " + m.model_part + "=" + (labels.empty () ? std::string ("#") : labels);
    }
    print_info ("  %s score %.3f (%d real matches):%s\n", h.model_name.c_str (), h.score, h.real_matches,
                matches.c_str ());
  }

  pcl_sq_tools::Stage saving ("Saving", out_path);
  std::string error;
  if (!sq::saveDetectionsJson (out_path, detections, error))
    return pcl_sq_tools::fail (kTool, error);
  saving.done ();

  if (!render_path.empty ())
  {
    pcl_sq_tools::Stage rendering ("Rendering", render_path);
    print_info ("\n");
    TempDir tmp;
    if (tmp.path.empty ())
      return pcl_sq_tools::fail (kTool, "cannot create a temporary directory for rendering");
    // The scene points: the labelled cloud, or points on the scene superquadrics.
    pcl::PointCloud<pcl::PointXYZL> points;
    if (labelled)
      points = *labelled;
    else
      for (const auto &p : parts)
        for (const auto &s : sq::sampleSurfaceUniform (p.model, 400, p.label + 1))
        {
          pcl::PointXYZL q;
          q.x = static_cast<float> (s.point.x ());
          q.y = static_cast<float> (s.point.y ());
          q.z = static_cast<float> (s.point.z ());
          q.label = p.label;
          points.push_back (q);
        }
    points.sensor_origin_ = loaded.origin;
    points.sensor_orientation_ = loaded.orientation;
    // The recognised model parts, labelled like the scene parts they matched (wildcards: new labels).
    std::vector<sq::SuperquadricPart> overlay;
    std::uint32_t next = 900000;
    for (const auto &h : detections)
      for (std::size_t i = 0; i < h.parts.size (); ++i)
      {
        sq::SuperquadricPart p;
        p.model = h.parts[i];
        p.label = h.matches[i].scene_label ? *h.matches[i].scene_label : next++;
        overlay.push_back (p);
      }
    if (points.empty ())
      return pcl_sq_tools::fail (kTool, "nothing to render (no scene points)");
    // The step panels: every scene part, and the scene parts the detections matched (a group: all its members).
    std::set<std::uint32_t> matched;
    for (const auto &h : detections)
      for (const auto &m : h.matches)
      {
        if (m.scene_label)
          matched.insert (*m.scene_label);
        matched.insert (m.scene_labels.begin (), m.scene_labels.end ());
      }
    std::vector<sq::SuperquadricPart> selected;
    for (const auto &p : parts)
      if (matched.count (p.label) != 0)
        selected.push_back (p);
    // Every panel is framed alike, so that they line up: on the recognised model parts, else (no detection) on the
    // scene's objects (its superquadrics, not the planes of its table and walls), else on every scene part, else on
    // the whole cloud.
    std::vector<sq::SuperquadricPart> framed = overlay;
    if (framed.empty ())
      for (const auto &p : parts)
        if (p.type == sq::PartModelType::SUPERQUADRIC)
          framed.push_back (p);
    if (framed.empty ())
      framed = parts;
    const std::string cloud_tmp = tmp.path + "/cloud.pcd", overlay_tmp = tmp.path + "/parts.pcd",
                      scene_tmp = tmp.path + "/scene_parts.pcd", frame_tmp = tmp.path + "/frame.pcd";
    if (pcl::io::savePCDFileBinary (cloud_tmp, points) != 0 || !sq::saveSuperquadricPCD (overlay_tmp, overlay, error) ||
        !sq::saveSuperquadricPCD (frame_tmp, framed, error) ||
        (render_steps == 1 && (!sq::saveSuperquadricPCD (scene_tmp, parts, error) ||
                               !sq::saveSuperquadricPCD (tmp.path + "/selected.pcd", selected, error))))
      return pcl_sq_tools::fail (kTool, "cannot write the temporary files for rendering " + error);
    const std::vector<std::string> framing =
        framed.empty () ? std::vector<std::string> {} : std::vector<std::string> {"-frame", frame_tmp};
    if (pcl_sq_tools::runSiblingRenderer (cloud_tmp, overlay.empty () ? "" : overlay_tmp, render_path, framing) != 0)
      return pcl_sq_tools::fail (kTool, "pcl_sq_render could not write " + render_path + " (detections are written)");
    if (render_steps == 1 &&
        (pcl_sq_tools::runSiblingRenderer (cloud_tmp, parts.empty () ? "" : scene_tmp, render_outputs[1], framing) != 0 ||
         pcl_sq_tools::runSiblingRenderer (cloud_tmp, selected.empty () ? "" : tmp.path + "/selected.pcd",
                                           render_outputs[2], framing) != 0))
      return pcl_sq_tools::fail (kTool, "pcl_sq_render could not write the step panels " + render_outputs[1] + ", " +
                                            render_outputs[2] + " (detections and " + render_path + " are written)");
    rendering.done ();
  }
  return 0;
}
