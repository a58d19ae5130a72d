/*
 * pcl_sq_recognize: part-level recognition of object models in a superquadric scene description (or a range image,
 * segmented first) with interpretation trees and verification (Krivic & Solina 2004).
 */
#include "depth_prior_options.h"
#include "option_table.h"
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
#include <cstring>
#include <set>

using namespace pcl::console;
namespace sq = pcl::superquadric;

namespace
{
const char *const kTool = "pcl_sq_recognize";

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
  std::string out_path, cloud_path, render_path, sensor_name = "auto";
  int max_detections = 16, open_joint = 0;
  bool paper_order = false, render_steps = false, trace = false, trace_all = false;
  sq::PartGroupingOptions grouping;
  sq::VerificationOptions verification;
  double score_margin = 1.0, up_angle = 180.0; // override the models' own when given
  double segment_threshold = 0.0;
  int smooth = 0;
  pcl_sq_tools::DepthPriorOptions depth_prior;
  pcl_sq_tools::OptionTable options (
      kTool,
      "Recognise part-level object models (interpretation trees with verification, Krivic & Solina 2004).\n\n"
      "Usage: pcl_sq_recognize scene.pcd model.json [more_models.json ...] -o detections.json [options]\n"
      "  scene.pcd: a superquadric set (docs/formats/superquadric_pcd_format.md), or a raw organized range image,\n"
      "             segmented first as pcl_sq_segment does. model.json: object models\n"
      "             (docs/formats/object_model_format.md), in the scene's units. Detections: docs/recognition.md.\n");
  options.section ("Options:");
  options.add ("-o", "F.json", out_path, "output detections (required)");
  options.add ("-cloud", "L.pcd", cloud_path, "labelled range image of a superquadric scene, for refits and free space");
  options.add ("-render", "F.png", render_path, "snapshot of the scene with the recognised parts (pcl_sq_render)");
  options.add ("-max_detections", "N", max_detections, "largest number of detections", 1, 100000);
  options.add ("-tolerance", "F", verification.centre_tolerance_factor,
               "configuration check: centre offset <= F x the part's largest semi-axis", 1e-9);
  options.add ("-free_space", "F", verification.max_free_space_fraction,
               "a matched part fails with more of its surface where the sensor saw through; 1 = off", 0.0);
  options.add ("-object_free_space", "F", verification.max_object_free_space_fraction,
               "the same for all matched parts together; 1 = off", 0.0);
  options.add ("-unseen_free_space", "F", verification.max_unseen_free_space_fraction,
               "the same for an unmatched part wherever it could hang; 1 = off", 0.0);
  options.custom ("-open_joint", "N", "bridge samples in seen free space that open a joint; 0 = off", "model's",
                  [&open_joint] (const std::string &text, std::string &why) {
                    char *end = nullptr;
                    const long v = std::strtol (text.c_str (), &end, 10);
                    if (text.empty () || *end != '\0' || v < 0 || v > 1000)
                    {
                      why = "must be a whole number in [0, 1000], got '" + text + "'";
                      return false;
                    }
                    open_joint = static_cast<int> (v);
                    return true;
                  });
  options.add ("-score_margin", "M", score_margin, "an interpretation scoring below P - M fails; 1 = off", 0.0, 1.0)
      .showDefault ("-score_margin", "model's");
  options.add ("-up_angle", "A", up_angle, "largest tilt (deg) of the model's up axis from the support normal; 180 = off",
               0.0, 180.0)
      .showDefault ("-up_angle", "model's");
  options.add ("-group_parts", "R", grouping.max_rms_ratio,
               "also match touching parts one superquadric fits within R x their RMS; 0 = off", 0.0, 100.0);
  options.add ("-group_fold", "A", grouping.max_concave_fold_deg, "never group across an inward fold over A degrees",
               0.0, 180.0);
  options.add ("-group_convex", "A", grouping.max_convex_fold_deg, "never group across an outward fold over A degrees",
               0.0, 180.0);
  options.section ("Raw range image (segmented first, as pcl_sq_segment):");
  pcl_sq_tools::addSensorPresetOption (options, sensor_name);
  options.add ("-threshold", "D", segment_threshold, "the segmentation's distance threshold; 0 = estimate", 0.0);
  options.add ("-smooth", "R", smooth, "smooth quantised depth first, radius R pixels; 0 = off", 0, 50);
  pcl_sq_tools::addDepthPriorOptions (options, depth_prior);
  options.section ("Diagnostics:");
  options.add ("-paper_order", paper_order, "scene order, verification at the leaves only (Algorithm 1)");
  options.add ("-render_steps", render_steps, "with -render F.png also F.parts.png and F.selected.png");
  options.flag ("-trace", trace, "print every verified or rejected interpretation to stderr");
  options.flag ("-trace_all", trace_all, "as -trace, and every inconsistent match and structural prune");
  // The model files' own -score_margin, -open_joint and -up_angle apply unless given here.
  if (const int status = options.handleHelp (argc, argv); status >= 0)
    return status;
  std::vector<std::string> positional, pcds, models;
  if (!options.parse (argc, argv, positional))
    return 1;
  pcds = pcl_sq_tools::withExtension (positional, ".pcd");
  models = pcl_sq_tools::withExtension (positional, ".json");
  if (pcds.size () + models.size () != positional.size ())
    return pcl_sq_tools::fail (kTool, "expected only .pcd and .json files besides the options (see -h)");
  trace = trace || trace_all;
  if (out_path.empty ())
    return pcl_sq_tools::fail (kTool, "missing -o detections.json (see -h)");
  if (options.given ("-open_joint"))
    verification.open_joint_samples = open_joint;
  if (options.given ("-score_margin"))
    verification.score_margin = score_margin;
  if (options.given ("-up_angle"))
    verification.max_up_angle = up_angle * M_PI / 180.0;
  if (render_steps && render_path.empty ())
    return pcl_sq_tools::fail (kTool, "-render_steps 1 needs -render F.png");
  // The step panels beside F.png: F.parts.png and F.selected.png.
  const std::string render_base =
      render_path.size () > 4 && render_path.compare (render_path.size () - 4, 4, ".png") == 0
          ? render_path.substr (0, render_path.size () - 4)
          : render_path;
  std::vector<std::string> render_outputs;
  if (!render_path.empty ())
    render_outputs.push_back (render_path);
  if (render_steps)
  {
    render_outputs.push_back (render_base + ".parts.png");
    render_outputs.push_back (render_base + ".selected.png");
  }
  // -sensor sets the segmentation's threshold and smoothing; -threshold and -smooth override it.
  const pcl_sq_tools::SensorPreset sensor = pcl_sq_tools::sensorPreset (sensor_name, options.given ("-sensor"));
  if (!options.given ("-threshold"))
    segment_threshold = sensor.threshold;
  if (!options.given ("-smooth"))
    smooth = sensor.smooth;
  depth_prior.given = pcl_sq_tools::depthPriorGiven (options);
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
    segmentation.setSmoothingRadius (smooth);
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
  recognition.setSearchOptions (paper_order ? sq::SearchOptions::paperAlgorithm () : sq::SearchOptions ());
  recognition.setVerificationOptions (verification);
  recognition.setMaxDetections (max_detections);
  // Part grouping is on by default (with a range image); asked for without one, the library says why there are
  // no groups.
  recognition.setPartGroupingOptions (grouping);
  if (grouping.max_rms_ratio == 0.0)
    recognition.setPartGrouping (false);
  else if (options.given ("-group_parts"))
    recognition.setPartGrouping (true);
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
    }, trace_all);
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
        (render_steps && (!sq::saveSuperquadricPCD (scene_tmp, parts, error) ||
                               !sq::saveSuperquadricPCD (tmp.path + "/selected.pcd", selected, error))))
      return pcl_sq_tools::fail (kTool, "cannot write the temporary files for rendering " + error);
    const std::vector<std::string> framing =
        framed.empty () ? std::vector<std::string> {} : std::vector<std::string> {"-frame", frame_tmp};
    if (pcl_sq_tools::runSiblingRenderer (cloud_tmp, overlay.empty () ? "" : overlay_tmp, render_path, framing) != 0)
      return pcl_sq_tools::fail (kTool, "pcl_sq_render could not write " + render_path + " (detections are written)");
    if (render_steps &&
        (pcl_sq_tools::runSiblingRenderer (cloud_tmp, parts.empty () ? "" : scene_tmp, render_outputs[1], framing) != 0 ||
         pcl_sq_tools::runSiblingRenderer (cloud_tmp, selected.empty () ? "" : tmp.path + "/selected.pcd",
                                           render_outputs[2], framing) != 0))
      return pcl_sq_tools::fail (kTool, "pcl_sq_render could not write the step panels " + render_outputs[1] + ", " +
                                            render_outputs[2] + " (detections and " + render_path + " are written)");
    rendering.done ();
  }
  return 0;
}
