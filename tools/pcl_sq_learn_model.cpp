/*
 * pcl_sq_learn_model: learns an object model's match constraints (V, V', S, H, D) and verification parameters
 * (P, E, D_i) from labelled example scans (Krivic & Solina 2004 set Table 3 "on the basis of thirty superquadric
 * reconstructions"; this makes that a tool).
 */
#include "depth_prior_options.h"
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
#include <sys/stat.h>

using namespace pcl::console;
namespace sq = pcl::superquadric;

namespace
{
const char *const kTool = "pcl_sq_learn_model";

void
printHelp (const char *name)
{
  const sq::LearningOptions o;
  print_info ("Learn an object model's match constraints (V, V', S, H, D) and verification parameters (P, E, D_i)\n"
              "from labelled example scans (Krivic & Solina 2004, Sec. 2.5-2.6 and 3.2).\n\n"
              "Usage: %s model.json scan.pcd [scan.pcd ...] -o learned.json [options]\n\n", name);
  print_info ("  model.json: the object model (docs/object_model_format.md); it names the constraints to learn and\n"
              "              supplies every value that cannot be learned (S_i, joints, unseen parts).\n"
              "  scan.pcd:   organized scans with the ground-truth 'label' field pcl_sq_synth writes (object o,\n"
              "              part p: 100 o + p + 1, p = the part's index in the model). The model's instances are\n"
              "              the objects of X.gt.json named like the model (or -object).\n"
              "  learned.json: the input model with the learned intervals and thresholds.\n\n");
  print_info ("Each scan is segmented (recover-and-select, pcl_sq_segment's defaults), every recovered superquadric\n"
              "is assigned to the model part holding most of its points (at least -min_overlap of them), and per\n"
              "model part the best-overlapping one gives the observations; intervals are the observed range with\n"
              "far outliers and -trim of each tail dropped, widened to [lo (1 - M), hi (1 + M)].\n\n");
  print_info ("Options:\n");
  print_info ("  -o F.json            output model (required)\n");
  print_info ("  -gt_parts            use the ground-truth superquadrics X.gt.pcd (labels = the scan's) instead of\n"
              "                       segmenting: fast, the paper's 'reconstruction' statistics\n");
  print_info ("  -segmented DIR       use DIR/X.labels.pcd and DIR/X.parts.pcd (pcl_sq_segment's outputs for X.pcd)\n"
              "                       instead of segmenting again\n");
  print_info ("  -object O            the model instance's object index in the labels, for scans without X.gt.json\n");
  print_info ("  -margin M            relative margin of the intervals, E and D_i        (default: %g)\n", o.margin);
  print_info ("  -trim T              fraction of observations dropped on each side       (default: %g)\n", o.trim);
  print_info ("  -outlier_factor K    far outliers dropped: |log v - median| > K robust sigmas and > log 10,\n"
              "                       0 = keep all                                        (default: %g)\n",
              o.outlier_factor);
  print_info ("  -min_overlap F       assignment: least fraction of a part's points        (default: %g)\n",
              o.min_overlap);
  print_info ("  -max_centre_offset F assignment: a part's centre within F RMS radii of its points' centroid,\n"
              "                       0 = any                                             (default: %g)\n",
              o.max_centre_offset);
  print_info ("  -min_points N        assignment: recovered parts with fewer points ignored (default: %d)\n",
              o.min_points);
  print_info ("  -min_observations N  fewer observations keep the input's value           (default: %d)\n",
              o.min_observations);
  print_info ("  -p_quantile Q        P = this quantile of the parts recovered per example (default: %g)\n",
              o.p_quantile);
  print_info ("  -min_P N             ... but at least N                                   (default: %d)\n",
              o.min_real_matches);
  print_info ("  -connected 0|1       learn P_c, the least number of matches joined to the central part\n"
              "                       through matched joints (the same quantile, at most P - 1: none when\n"
              "                       P = 1); 0 writes none (P_c not checked, even if the input has one)\n"
              "                                                                        (default: 1)\n");
  print_info ("  -verification 0|1    learn E and D_i from refits of the correct interpretation (default: 1)\n");
  print_info ("  -score_margin M      with -verification 1: the model's score margin, an interpretation\n"
              "                       scoring below P - M fails (pcl_sq_recognize -score_margin); [0, 1],\n"
              "                       1 = none (figurine_segmented.json: -margin 0.4 -score_margin 0.5)\n"
              "                                                                        (default: %g)\n",
              o.score_margin);
  print_info ("  -open_joint N        with -verification 1: the model's open-joint sample count, a child\n"
              "                       across a joint seen open does not count towards P_c\n"
              "                       (pcl_sq_recognize -open_joint); 0 = none (figurine_segmented.json: 3)\n"
              "                                                                        (default: %d)\n",
              o.open_joint_samples);
  print_info ("  -up_axis 0|1         with -verification 1: learn the model's up axis, the direction away from\n"
              "                       the scans' support plane (their largest plane part) in the central part's\n"
              "                       frame, and the largest angle it may tilt (pcl_sq_recognize -up_angle)\n"
              "                       (figurine_segmented.json: 1)                      (default: %d)\n",
              o.learn_up_axis ? 1 : 0);
  print_info ("  -tolerance F         E/D_i: the configuration check, as pcl_sq_recognize's (default: %g)\n",
              o.verification.centre_tolerance_factor);
  print_info ("  -all_constraints     also learn S and H for every part and D to each joint parent\n");
  print_info ("  -threshold D         segmentation distance threshold, 0 = estimate       (default: 0)\n");
  print_info ("  -smooth R            segmentation: smooth quantised depth first over radius R pixels, 0 = off\n"
              "                       (as pcl_sq_segment -smooth; people at Kinect range: 3)  (default: 0)\n");
  print_info ("  the tool's own segmentation, as pcl_sq_segment:\n");
  pcl_sq_tools::printSensorPresetHelp ();
  pcl_sq_tools::printDepthPriorHelp ();
  print_info ("  -threads N           segmentation threads, 0 = all cores (no effect on results) (default: 0)\n");
  print_info ("  -h                   this help\n");
}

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

bool
inRange (double v, double lo, double hi)
{
  return std::isfinite (v) && v >= lo && v <= hi;
}
} // namespace

int
main (int argc, char **argv)
{
  if (const int status = pcl_sq_tools::handleHelp (argc, argv, printHelp); status >= 0)
    return status;
  std::string out_path, segmented_dir;
  parse_argument (argc, argv, "-o", out_path);
  parse_argument (argc, argv, "-segmented", segmented_dir);
  const bool gt_parts = find_switch (argc, argv, "-gt_parts");
  sq::LearningOptions options;
  options.all_constraints = find_switch (argc, argv, "-all_constraints");
  int object = -1, verification = 1, connected = 1, threads = 0;
  int up_axis = options.learn_up_axis ? 1 : 0;
  pcl_sq_tools::SensorPreset sensor;
  if (!pcl_sq_tools::parseSensorPreset (argc, argv, kTool, sensor))
    return 1;
  double threshold = sensor.threshold;
  int smooth = sensor.smooth;
  if (!pcl_sq_tools::parseOption (argc, argv, "-object", object) ||
      !pcl_sq_tools::parseOption (argc, argv, "-margin", options.margin) ||
      !pcl_sq_tools::parseOption (argc, argv, "-trim", options.trim) ||
      !pcl_sq_tools::parseOption (argc, argv, "-outlier_factor", options.outlier_factor) ||
      !pcl_sq_tools::parseOption (argc, argv, "-max_centre_offset", options.max_centre_offset) ||
      !pcl_sq_tools::parseOption (argc, argv, "-tolerance", options.verification.centre_tolerance_factor) ||
      !pcl_sq_tools::parseOption (argc, argv, "-min_overlap", options.min_overlap) ||
      !pcl_sq_tools::parseOption (argc, argv, "-min_points", options.min_points) ||
      !pcl_sq_tools::parseOption (argc, argv, "-min_observations", options.min_observations) ||
      !pcl_sq_tools::parseOption (argc, argv, "-p_quantile", options.p_quantile) ||
      !pcl_sq_tools::parseOption (argc, argv, "-score_margin", options.score_margin) ||
      !pcl_sq_tools::parseOption (argc, argv, "-open_joint", options.open_joint_samples) ||
      !pcl_sq_tools::parseOption (argc, argv, "-min_P", options.min_real_matches) ||
      !pcl_sq_tools::parseOption (argc, argv, "-verification", verification) ||
      !pcl_sq_tools::parseOption (argc, argv, "-connected", connected) ||
      !pcl_sq_tools::parseOption (argc, argv, "-up_axis", up_axis) ||
      !pcl_sq_tools::parseOption (argc, argv, "-threshold", threshold) ||
      !pcl_sq_tools::parseOption (argc, argv, "-smooth", smooth) ||
      !pcl_sq_tools::parseOption (argc, argv, "-threads", threads))
    return 1;
  options.learn_verification = verification == 1;
  options.learn_min_connected = connected == 1;
  if (out_path.empty ())
    return pcl_sq_tools::fail (kTool, "missing -o learned.json (see -h)");
  if (find_argument (argc, argv, "-object") >= 0 && !(object >= 0 && object < 10000000))
    return pcl_sq_tools::fail (kTool, "-object must be an object index >= 0");
  if (!inRange (options.margin, 0.0, 10.0))
    return pcl_sq_tools::fail (kTool, "-margin must be a number in [0, 10]");
  if (!inRange (options.trim, 0.0, 0.4999))
    return pcl_sq_tools::fail (kTool, "-trim must be a number in [0, 0.5)");
  if (!inRange (options.max_centre_offset, 0.0, 1e6))
    return pcl_sq_tools::fail (kTool, "-max_centre_offset must be a non-negative number");
  if (!inRange (options.outlier_factor, 0.0, 1e6))
    return pcl_sq_tools::fail (kTool, "-outlier_factor must be a non-negative number");
  const double tolerance = options.verification.centre_tolerance_factor;
  if (!(tolerance > 0.0) || !inRange (tolerance, 0.0, 1e6))
    return pcl_sq_tools::fail (kTool, "-tolerance must be a positive number");
  if (!(options.min_overlap > 0.0) || !inRange (options.min_overlap, 0.0, 1.0))
    return pcl_sq_tools::fail (kTool, "-min_overlap must be a number in (0, 1]");
  if (!inRange (options.p_quantile, 0.0, 1.0))
    return pcl_sq_tools::fail (kTool, "-p_quantile must be a number in [0, 1]");
  if (!inRange (options.score_margin, 0.0, 1.0))
    return pcl_sq_tools::fail (kTool, "-score_margin must be a number in [0, 1] (1: no score threshold)");
  if (options.open_joint_samples < 0 || options.open_joint_samples > 1000)
    return pcl_sq_tools::fail (kTool, "-open_joint must be an integer in [0, 1000] (0: none)");
  if (options.min_points < 1 || options.min_observations < 1 || options.min_real_matches < 1)
    return pcl_sq_tools::fail (kTool, "-min_points, -min_observations and -min_P must be >= 1");
  if (verification != 0 && verification != 1)
    return pcl_sq_tools::fail (kTool, "-verification must be 0 or 1");
  if (connected != 0 && connected != 1)
    return pcl_sq_tools::fail (kTool, "-connected must be 0 or 1");
  if (up_axis != 0 && up_axis != 1)
    return pcl_sq_tools::fail (kTool, "-up_axis must be 0 or 1");
  options.learn_up_axis = up_axis == 1;
  if (!inRange (threshold, 0.0, 1e15))
    return pcl_sq_tools::fail (kTool, "-threshold must be a non-negative number (0 = estimate)");
  if (smooth < 0 || smooth > 50)
    return pcl_sq_tools::fail (kTool, "-smooth must be a radius in [0, 50] pixels (0 = off)");
  pcl_sq_tools::DepthPriorOptions depth_prior;
  if (!pcl_sq_tools::parseDepthPriorOptions (argc, argv, kTool, depth_prior))
    return 1;
  if ((gt_parts || !segmented_dir.empty ()) && (smooth > 0 || threshold > 0 || depth_prior.given || sensor.given))
    print_warn ("Note: -sensor, -threshold, -smooth, -depth_prior and -depth_ratio apply to "
                "the tool's own segmentation only "
                "(not with -gt_parts or -segmented).\n");
  if (threads < 0 || threads > 1024)
    return pcl_sq_tools::fail (kTool, "-threads must be in [0, 1024]");
  if (gt_parts && !segmented_dir.empty ())
    return pcl_sq_tools::fail (kTool, "-gt_parts and -segmented exclude each other");
  if (threads > 0)
    omp_set_num_threads (threads);

  std::vector<std::string> scans, models;
  const std::set<std::string> valued {"-o", "-segmented", "-object", "-margin", "-trim", "-outlier_factor",
                                      "-tolerance", "-max_centre_offset", "-min_overlap", "-min_points",
                                      "-min_observations", "-p_quantile", "-score_margin", "-open_joint", "-min_P", "-verification", "-connected", "-up_axis", "-threshold",
                                      "-smooth", "-threads", "-depth_prior", "-depth_ratio", "-sensor"};
  std::string unexpected;
  if (!pcl_sq_tools::splitPositional (argc, argv, valued, {"-gt_parts", "-all_constraints"}, scans, models, unexpected))
    return pcl_sq_tools::fail (kTool, "unexpected argument '" + unexpected + "' (see -h)");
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
