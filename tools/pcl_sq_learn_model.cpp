/*
 * pcl_sq_learn_model: learns an object model's match constraints (V, V', S, H, D) and verification parameters
 * (P, E, D_i) from labelled example scans (Krivic & Solina 2004 set Table 3 "on the basis of thirty superquadric
 * reconstructions"; this makes that a tool).
 */
#include "depth_prior_options.h"
#include "option_table.h"
#include "sensor_preset.h"
#include "tool_common.h"

#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/recognition/model_learning.h>
#include <pcl/superquadric/common/object_model.h>
#include <pcl/superquadric/segmentation/segmentation_evaluation.h>
#include <pcl/superquadric/io/superquadric_io.h>
#include <pcl/superquadric/segmentation/superquadric_segmentation.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/common/io.h>
#include <pcl/conversions.h>

#include <nlohmann/json.hpp>

#include <omp.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <cstring>
#include <sys/stat.h>

using namespace pcl::console;
namespace sq = pcl::superquadric;

namespace
{
const char *const kTool = "pcl_sq_learn_model";

std::string
stripPcd (const std::string &path)
{
  return path.size () > 4 && path.substr (path.size () - 4) == ".pcd" ? path.substr (0, path.size () - 4) : path;
}

std::string
baseName (const std::string &path)
{
  const std::size_t slash = path.find_last_of ('/');
  return slash == std::string::npos ? path : path.substr (slash + 1);
}

bool
fileExists (const std::string &path)
{
  struct stat s;
  return ::stat (path.c_str (), &s) == 0 && S_ISREG (s.st_mode);
}

/** The object indices of the model's instances from the scan's ground-truth sidecar. */
bool
instancesFromSidecar (const std::string &path, const std::string &model_name, std::vector<int> &objects,
                      std::string &error)
{
  std::ifstream in (path);
  if (!in)
  {
    error = "cannot read '" + path + "'";
    return false;
  }
  std::stringstream text;
  text << in.rdbuf ();
  const nlohmann::json j = nlohmann::json::parse (text.str (), nullptr, /*allow_exceptions=*/ false);
  if (j.is_discarded () || !j.is_object () || !j.contains ("objects") || !j["objects"].is_array ())
  {
    error = "'" + path + "' is not a scan ground-truth file (no 'objects' array)";
    return false;
  }
  objects.clear ();
  for (std::size_t o = 0; o < j["objects"].size (); ++o)
  {
    const auto &obj = j["objects"][o];
    if (obj.is_object () && obj.contains ("model_name") && obj["model_name"].is_string () &&
        obj["model_name"].get<std::string> () == model_name)
      objects.push_back (static_cast<int> (o));
  }
  return true;
}

/** Loads a cloud with a 'label' field into x y z label (labels validated by extractLabels). */
bool
loadLabelled (const std::string &path, pcl::PointCloud<pcl::PointXYZL>::Ptr &cloud, std::vector<std::uint32_t> &labels,
              const std::string &field = "label")
{
  pcl_sq_tools::LoadedCloud loaded;
  if (!pcl_sq_tools::loadCloud (path, loaded))
    return false;
  std::string error;
  if (!sq::extractLabels (loaded.blob, labels, error, field))
  {
    pcl_sq_tools::fail (kTool, "'" + path + "': " + error);
    return false;
  }
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::fromPCLPointCloud2 (loaded.blob, xyz);
  cloud.reset (new pcl::PointCloud<pcl::PointXYZL>);
  cloud->width = xyz.width;
  cloud->height = xyz.height;
  cloud->sensor_origin_ = loaded.origin;
  cloud->sensor_orientation_ = loaded.orientation;
  cloud->resize (xyz.size ());
  for (std::size_t i = 0; i < xyz.size (); ++i)
  {
    (*cloud)[i].x = xyz[i].x;
    (*cloud)[i].y = xyz[i].y;
    (*cloud)[i].z = xyz[i].z;
    (*cloud)[i].label = i < labels.size () ? labels[i] : 0;
  }
  return true;
}

} // namespace

int
main (int argc, char **argv)
{
  std::string out_path, segmented_dir, sensor_name = "auto";
  bool gt_parts = false;
  sq::LearningOptions options;
  int object = -1, threads = 0, smooth = 0;
  double threshold = 0.0;
  pcl_sq_tools::DepthPriorOptions depth_prior;
  pcl_sq_tools::OptionTable table (
      kTool,
      "Learn an object model's match constraints (V, V', S, H, D) and verification parameters (P, E, D_i) from\n"
      "labelled example scans (Krivic & Solina 2004, Sec. 2.5-2.6 and 3.2; docs/learning.md).\n\n"
      "Usage: pcl_sq_learn_model model.json scan.pcd [scan.pcd ...] -o learned.json [options]\n"
      "  model.json: the model (docs/formats/object_model_format.md): the constraints to learn, and every value\n"
      "              that cannot be learned. scan.pcd: organized scans with pcl_sq_synth's ground-truth 'label'\n"
      "              (object o, part p: 100 o + p + 1); the instances are X.gt.json's objects named like the model.\n"
      "  Each scan is segmented as pcl_sq_segment does; intervals are the observed range, trimmed, widened by -margin.\n");
  table.section ("Options:");
  table.add ("-o", "F.json", out_path, "output model (required)");
  table.flag ("-gt_parts", gt_parts, "use the ground-truth superquadrics X.gt.pcd instead of segmenting");
  table.add ("-segmented", "DIR", segmented_dir, "use DIR/X.labels.pcd and DIR/X.parts.pcd instead of segmenting");
  table.add ("-object", "O", object, "the instance's object index, for scans without X.gt.json", 0, 9999999)
      .showDefault ("-object", "from X.gt.json");
  table.add ("-margin", "M", options.margin, "relative margin of the intervals, E and D_i", 0.0, 10.0);
  table.add ("-trim", "T", options.trim, "fraction of observations dropped on each side", 0.0, 0.4999);
  table.add ("-outlier_factor", "K", options.outlier_factor, "far outliers dropped beyond K robust sigmas; 0 = keep",
             0.0, 1e6);
  table.add ("-min_overlap", "F", options.min_overlap, "assignment: least fraction of a part's points", 1e-12, 1.0);
  table.add ("-max_centre_offset", "F", options.max_centre_offset,
             "assignment: centre within F RMS radii of its points; 0 = any", 0.0, 1e6);
  table.add ("-min_points", "N", options.min_points, "assignment: recovered parts with fewer points ignored", 1);
  table.add ("-min_observations", "N", options.min_observations, "fewer observations keep the input's value", 1);
  table.add ("-p_quantile", "Q", options.p_quantile, "P = this quantile of the parts recovered per example", 0.0, 1.0);
  table.add ("-min_P", "N", options.min_real_matches, "... but at least N", 1);
  table.add ("-connected", options.learn_min_connected, "learn P_c, the matches joined to the central part");
  table.add ("-verification", options.learn_verification, "learn E and D_i from refits of the correct interpretation");
  table.add ("-score_margin", "M", options.score_margin, "the model's score margin (pcl_sq_recognize -score_margin)",
             0.0, 1.0);
  table.add ("-open_joint", "N", options.open_joint_samples, "the model's open-joint samples; 0 = none", 0, 1000);
  table.add ("-up_axis", options.learn_up_axis, "learn the up axis from the scans' support plane, and its tilt");
  table.add ("-tolerance", "F", options.verification.centre_tolerance_factor,
             "E/D_i: the configuration check, as pcl_sq_recognize's", 1e-12, 1e6);
  table.flag ("-all_constraints", options.all_constraints, "also learn S and H for every part and D to each parent");
  table.section ("The tool's own segmentation (as pcl_sq_segment):");
  pcl_sq_tools::addSensorPresetOption (table, sensor_name);
  table.add ("-threshold", "D", threshold, "segmentation distance threshold; 0 = estimate", 0.0, 1e15);
  table.add ("-smooth", "R", smooth, "smooth quantised depth first, radius R pixels; 0 = off", 0, 50);
  pcl_sq_tools::addDepthPriorOptions (table, depth_prior);
  table.add ("-threads", "N", threads, "segmentation threads, 0 = all cores (no effect on results)", 0, 1024);
  if (const int status = table.handleHelp (argc, argv); status >= 0)
    return status;
  std::vector<std::string> positional, scans, models;
  if (!table.parse (argc, argv, positional))
    return 1;
  scans = pcl_sq_tools::withExtension (positional, ".pcd");
  models = pcl_sq_tools::withExtension (positional, ".json");
  if (scans.size () + models.size () != positional.size ())
    return pcl_sq_tools::fail (kTool, "expected only .pcd and .json files besides the options (see -h)");
  if (out_path.empty ())
    return pcl_sq_tools::fail (kTool, "missing -o learned.json (see -h)");
  // -sensor sets the segmentation's threshold and smoothing; -threshold and -smooth override it.
  const pcl_sq_tools::SensorPreset sensor = pcl_sq_tools::sensorPreset (sensor_name, table.given ("-sensor"));
  if (!table.given ("-threshold"))
    threshold = sensor.threshold;
  if (!table.given ("-smooth"))
    smooth = sensor.smooth;
  depth_prior.given = pcl_sq_tools::depthPriorGiven (table);
  if ((gt_parts || !segmented_dir.empty ()) && (smooth > 0 || threshold > 0 || depth_prior.given || sensor.given))
    print_warn ("Note: -sensor, -threshold, -smooth, -depth_prior and -depth_ratio apply to "
                "the tool's own segmentation only "
                "(not with -gt_parts or -segmented).\n");
  if (gt_parts && !segmented_dir.empty ())
    return pcl_sq_tools::fail (kTool, "-gt_parts and -segmented exclude each other");
  if (threads > 0)
    omp_set_num_threads (threads);
  if (models.size () != 1)
    return pcl_sq_tools::fail (kTool, "expected one model .json file (see -h)");
  if (scans.empty ())
    return pcl_sq_tools::fail (kTool, "expected at least one scan .pcd file (see -h)");
  std::vector<std::string> inputs = scans;
  inputs.push_back (models[0]);
  if (!pcl_sq_tools::checkNotOverwritingInputs (out_path, inputs))
    return 1;

  pcl_sq_tools::Stage loading_model ("Loading", models[0]);
  sq::ObjectModel model;
  std::string error;
  if (!sq::loadObjectModel (models[0], model, error))
    return pcl_sq_tools::fail (kTool, error);
  loading_model.done (std::to_string (model.parts.size ()) + " parts");

  std::vector<sq::LearningExample> examples;
  for (const std::string &scan : scans)
  {
    const std::string stem = stripPcd (scan);
    pcl_sq_tools::Stage stage (gt_parts ? "Loading" : segmented_dir.empty () ? "Segmenting" : "Loading", scan);
    std::vector<int> objects;
    if (object >= 0)
      objects = {object};
    else if (!fileExists (stem + ".gt.json"))
      return pcl_sq_tools::fail (kTool, "no ground-truth sidecar '" + stem + ".gt.json' to find the model's "
                                        "instances (give -object O)");
    else if (!instancesFromSidecar (stem + ".gt.json", model.name, objects, error))
      return pcl_sq_tools::fail (kTool, error);
    pcl::PointCloud<pcl::PointXYZL>::Ptr truth_cloud;
    std::vector<std::uint32_t> truth_labels;
    if (!loadLabelled (scan, truth_cloud, truth_labels))
      return 1;
    sq::LearningExample example;
    example.name = baseName (scan);
    if (gt_parts)
    {
      if (!sq::loadSuperquadricPCD (stem + ".gt.pcd", example.parts, error))
        return pcl_sq_tools::fail (kTool, error);
      example.cloud = truth_cloud;
    }
    else if (!segmented_dir.empty ())
    {
      const std::string base = segmented_dir + "/" + baseName (stem);
      pcl::PointCloud<pcl::PointXYZL>::Ptr labels;
      std::vector<std::uint32_t> seg_labels;
      if (!loadLabelled (base + ".labels.pcd", labels, seg_labels))
        return 1;
      if (labels->size () != truth_cloud->size () || labels->width != truth_cloud->width)
        return pcl_sq_tools::fail (kTool, "'" + base + ".labels.pcd' is " + std::to_string (labels->width) + "x" +
                                              std::to_string (labels->height) + ", the scan " +
                                              std::to_string (truth_cloud->width) + "x" +
                                              std::to_string (truth_cloud->height));
      if (!sq::loadSuperquadricPCD (base + ".parts.pcd", example.parts, error))
        return pcl_sq_tools::fail (kTool, error);
      example.cloud = labels;
    }
    else
    {
      if (!truth_cloud->isOrganized ())
        return pcl_sq_tools::fail (kTool, "'" + scan + "' is not organized: recover-and-select needs a range image");
      pcl::PointCloud<pcl::PointXYZ>::Ptr xyz (new pcl::PointCloud<pcl::PointXYZ>);
      pcl::copyPointCloud (*truth_cloud, *xyz);
      sq::SuperquadricSegmentation<pcl::PointXYZ> segmentation;
      segmentation.setFamilies (pcl_sq_tools::segmentationFamilies (depth_prior));
      segmentation.setInputCloud (xyz);
      sq::RecoverAndSelectParameters parameters;
      parameters.distance_threshold = threshold;
      parameters.smooth_radius = smooth;
      segmentation.setParameters (parameters);
      std::vector<pcl::PointIndices> clusters;
      if (!segmentation.segment (clusters, example.parts))
        return pcl_sq_tools::fail (kTool, "segmentation of '" + scan + "' failed (see the message above)");
      // The parts as pcl_sq_segment stores them (single precision), so that learning from this segmentation and
      // from pcl_sq_segment's files (-segmented) gives the same model: a verification refit may settle in another
      // minimum from a start that differs in the 7th digit.
      for (sq::SuperquadricPart &part : example.parts)
      {
        sq::SuperquadricPart stored;
        if (sq::fromPoint (sq::toPoint (part), stored))
          part = stored;
      }
      pcl::PointCloud<pcl::PointXYZL>::Ptr labelled (new pcl::PointCloud<pcl::PointXYZL> (*truth_cloud));
      const auto &labels = segmentation.getLabels ();
      for (std::size_t i = 0; i < labelled->size (); ++i)
        (*labelled)[i].label = i < labels.size () ? labels[i] : 0;
      example.cloud = labelled;
    }
    for (const int o : objects)
    {
      sq::LearningExample e = example;
      e.truth = sq::truthFromScannerLabels (truth_labels, o, static_cast<int> (model.parts.size ()));
      if (objects.size () > 1)
        e.name += " object " + std::to_string (o);
      examples.push_back (e);
    }
    stage.done (std::to_string (example.parts.size ()) + " parts, " + std::to_string (objects.size ()) +
                " instance(s)");
  }
  if (examples.empty ())
    return pcl_sq_tools::fail (kTool, "no instance of '" + model.name + "' in the scans (see their .gt.json)");

  pcl_sq_tools::Stage learning ("Learning", "from " + std::to_string (examples.size ()) + " examples");
  sq::ModelLearning learner;
  learner.setInputModel (model);
  learner.setOptions (options);
  sq::ObjectModel learned;
  sq::LearningReport report;
  if (!learner.learn (examples, learned, report))
    return pcl_sq_tools::fail (kTool, "learning failed (see the message above)");
  learning.done ("P = " + std::to_string (report.min_real_matches) + ", P_c = " +
                 std::to_string (report.min_connected_matches));
  print_info ("%s", sq::toText (report).c_str ());

  // The learned model, with a description of how it was made (parseObjectModel reads it like any model).
  nlohmann::ordered_json j = nlohmann::ordered_json::parse (sq::toJson (learned), nullptr, false);
  if (j.is_discarded ())
    return pcl_sq_tools::fail (kTool, "internal error: the learned model is not valid JSON");
  std::ostringstream description;
  description << "Learned by pcl_sq_learn_model from " << examples.size () << " example(s) ("
              << (gt_parts ? "ground-truth superquadrics" : "segmented scans") << ") with " << models[0]
              << " as the input model: margin " << options.margin << ", trim " << options.trim << ", min_overlap "
              << options.min_overlap << ", min_observations " << options.min_observations << ", P quantile "
              << options.p_quantile << " (at least " << options.min_real_matches << ")"
              << (report.min_connected_matches > 0 ? ", P_c learned" : ", no P_c")
              << (options.learn_verification ? ", E and D_i learned" : ", verification kept");
  if (options.learn_verification && options.score_margin < 1.0) // as ModelLearning writes it
    description << ", score margin " << options.score_margin;
  if (options.learn_verification && options.open_joint_samples > 0)
    description << ", open joints at " << options.open_joint_samples << " samples";
  if (options.learn_verification && options.learn_up_axis && report.up_angle.learned)
    description << ", up axis learned";
  description
              << (options.all_constraints ? ", all constraints" : "") << ". Not learned (kept from the input):";
  int kept = 0;
  for (const auto &p : report.parts)
    for (const auto &q : p.quantities)
      if (!q.learned)
      {
        description << (kept++ ? ", " : " ") << p.part << " " << q.what << (q.constrained ? "" : " (left out)");
      }
  if (!kept)
    description << " nothing";
  description << ".";
  j["description"] = description.str ();
  std::string text = j.dump (2) + "\n";
  sq::ObjectModel check;
  if (!sq::parseObjectModel (text, check, error))
    return pcl_sq_tools::fail (kTool, "internal error: the learned model does not validate: " + error);
  pcl_sq_tools::Stage saving ("Saving", out_path);
  if (!sq::writeTextFileAtomically (out_path, text, error))
    return pcl_sq_tools::fail (kTool, error);
  saving.done ();
  return 0;
}
