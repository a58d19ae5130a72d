/*
 * pcl_sq_segment: recover-and-select segmentation of an organized range image into superquadric parts and planes.
 */
#include "depth_prior_options.h"
#include "sensor_preset.h"
#include "tool_common.h"

#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/io/superquadric_io.h>
#include <pcl/superquadric/segmentation/superquadric_segmentation.h>

#include <pcl/common/io.h>
#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/png_io.h>
#include <pcl/point_types.h>

#include <omp.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <climits>
#include <cmath>
#include <fstream>
#include <limits>

using namespace pcl::console;
namespace sq = pcl::superquadric;

namespace
{
const char *const kTool = "pcl_sq_segment";

void
printHelp (const char *name)
{
  const sq::RecoverAndSelectParameters d;
  print_info ("Segment an organized range image into superquadric parts and planes (recover-and-select).\n\n"
              "Usage: %s in.pcd labels.pcd parts.pcd [options]\n\n", name);
  print_info ("  labels.pcd: the input cloud with every field and its sensor pose, plus a uint32 'label' field\n"
              "              (0 = unassigned, else the part's label); an existing 'label' field is kept, renamed\n"
              "              'input_label'.\n"
              "  parts.pcd:  one PointSuperquadric per part, 'label' matching labels.pcd; model_type 0 is a\n"
              "              superquadric, 1 a plane patch (normal = the rotation's local z, half extents a1 a2).\n\n");
  print_info ("Options:\n");
  print_info ("  -threshold D     largest point-to-model distance, cloud units; 0 = %g x the image's noise\n"
              "                   (median RMS residual of local quadric fits to 9x9 windows); when the depth\n"
              "                   is quantised (Kinect disparity steps, detected from the cloud along the\n"
              "                   sensor's z axis) the noise is at least %g x the depth step at the median\n"
              "                   depth (mOSD: 3.9-4.6 mm, 10 of 14 objects; see the README)   (default: 0)\n",
              d.threshold_noise_factor, d.depth_step_noise_factor);
  pcl_sq_tools::printSensorPresetHelp ();
  print_info ("  -seed_spacing P  distance between seed windows, pixels                      (default: %d)\n", d.seed_spacing);
  print_info ("  -seed_window P   side of a seed window, pixels                              (default: %d)\n", d.seed_window);
  print_info ("  -min_size N      smallest part kept, points                                 (default: %d)\n", d.min_region_size);
  print_info ("  -stages N        largest number of growing stages                           (default: %d)\n", d.max_stages);
  print_info ("  -min_growth F    a part stops growing when a stage adds under this fraction of its\n"
              "                   points (converged); 0 = while any point is added          (default: %g)\n",
              d.min_growth_fraction);
  print_info ("  -reseed N        re-seeding passes on what is left unexplained, 0 = off      (default: %d)\n",
              d.reseed_passes);
  print_info ("  -families F      plane,superquadric or superquadric (the seeds' family first) (default: plane,superquadric)\n");
  print_info ("  -smooth R        when the depth is quantised: smooth it first (edge-preserving, along the\n"
              "                   sensor rays) over windows of radius R pixels, 0 = off; for Kinect clouds\n"
              "                   whose depth step at the subjects' range exceeds the threshold (people at\n"
              "                   2.4-3.8 m with -threshold 0.01: -smooth 3)                   (default: %d)\n",
              d.smooth_radius);
  print_info ("  -smooth_sigma S  the smoothing's range sigma, in depth steps                 (default: %g)\n",
              d.smooth_range_sigma);
  pcl_sq_tools::printDepthPriorHelp ();
  print_info ("  -threads N       OpenMP threads, 0 = all cores (the result does not depend on it) (default: 0)\n");
  print_info ("  -render F.png    also write a snapshot with pcl_sq_render (needs an X display or Xvfb)\n");
  print_info ("  -label_image F.png  also write the label image (a colour per part, grey = unassigned,\n"
              "                   black = no point); needs no display\n");
  print_info ("  -h               this help\n\n");
  print_info ("Units: thresholds are in the cloud's units (mm for the simulated scans, m for Kinect clouds); the\n"
              "default estimate adapts to both.\n");
}

bool
parsePositive (int argc, char **argv, const char *option, int &value, int lo, int hi)
{
  double v = value;
  if (find_argument (argc, argv, option) < 0)
    return true;
  if (parse_argument (argc, argv, option, v) < 0)
    v = std::numeric_limits<double>::quiet_NaN (); // given, but not a number: refused below
  if (!(v >= lo && v <= hi) || std::floor (v) != v)
  {
    print_error ("[%s] Error: %s must be an integer in [%d, %d].\n", kTool, option, lo, hi);
    return false;
  }
  value = static_cast<int> (v);
  return true;
}

/** The label image: one colour per label (hues spread by the golden ratio), grey for unassigned valid points,
  * black where the cloud has no point. */
bool
writeLabelImage (const std::string &path, const pcl::PointCloud<pcl::PointXYZ> &cloud,
                 const std::vector<std::uint32_t> &labels, std::string &error)
{
  std::vector<unsigned char> rgb (3 * cloud.size (), 0);
  for (std::size_t i = 0; i < cloud.size (); ++i)
  {
    if (!std::isfinite (cloud[i].x) || !std::isfinite (cloud[i].y) || !std::isfinite (cloud[i].z))
      continue;
    unsigned char *c = &rgb[3 * i];
    if (labels[i] == 0)
    {
      c[0] = c[1] = c[2] = 128;
      continue;
    }
    const double h = std::fmod (labels[i] * 0.618033988749895, 1.0) * 6.0;
    const double x = 1.0 - std::abs (std::fmod (h, 2.0) - 1.0);
    const double r[6] = {1, x, 0, 0, x, 1}, g[6] = {x, 1, 1, x, 0, 0}, b[6] = {0, 0, x, 1, 1, x};
    const int k = static_cast<int> (h) % 6;
    const double value = 0.55 + 0.45 * ((labels[i] / 7) % 2); // neighbours in hue differ in brightness
    c[0] = static_cast<unsigned char> (255.0 * value * r[k]);
    c[1] = static_cast<unsigned char> (255.0 * value * g[k]);
    c[2] = static_cast<unsigned char> (255.0 * value * b[k]);
  }
  return sq::writeFileAtomically (
      path,
      [&] (const std::string &tmp) {
        // PCL's PNG writer reports no failure, and VTK's behind it leaks its libpng state when it cannot open
        // the file: create the file first, and check that something was written.
        if (!std::ofstream (tmp, std::ios::binary))
        {
          error = "cannot create " + tmp;
          return false;
        }
        pcl::io::saveRgbPNGFile (tmp, rgb.data (), static_cast<int> (cloud.width), static_cast<int> (cloud.height));
        struct stat written {};
        return ::stat (tmp.c_str (), &written) == 0 && written.st_size > 0;
      },
      error);
}

} // namespace

int
main (int argc, char **argv)
{
  if (const int status = pcl_sq_tools::handleHelp (argc, argv, printHelp); status >= 0)
    return status;
  std::string render_path, label_image_path;
  parse_argument (argc, argv, "-render", render_path);
  parse_argument (argc, argv, "-label_image", label_image_path);
  const std::vector<std::string> files = pcl_sq_tools::filesWithExtension (argc, argv, ".pcd");
  if (files.size () != 3)
    return pcl_sq_tools::fail (kTool, "expected three .pcd files: in.pcd labels.pcd parts.pcd (see -h)");
  const std::string &in_path = files[0];
  const std::string &labels_path = files[1];
  const std::string &parts_path = files[2];
  if (labels_path == parts_path)
    return pcl_sq_tools::fail (kTool, "labels.pcd and parts.pcd must be different files");
  if (!pcl_sq_tools::checkNotOverwritingInputs (labels_path, {in_path}) ||
      !pcl_sq_tools::checkNotOverwritingInputs (parts_path, {in_path}) ||
      (!label_image_path.empty () && !pcl_sq_tools::checkNotOverwritingInputs (label_image_path, {in_path})))
    return 1;

  sq::RecoverAndSelectParameters parameters;
  pcl_sq_tools::SensorPreset sensor;
  if (!pcl_sq_tools::parseSensorPreset (argc, argv, kTool, sensor))
    return 1;
  parameters.smooth_radius = sensor.smooth;
  double threshold = sensor.threshold;
  if (!pcl_sq_tools::parseOption (argc, argv, "-threshold", threshold))
    return 1;
  if (!(threshold >= 0.0) || !std::isfinite (threshold))
    return pcl_sq_tools::fail (kTool, "-threshold must be a non-negative number (0 = estimate)");
  parameters.distance_threshold = threshold;
  if (!pcl_sq_tools::parseOption (argc, argv, "-min_growth", parameters.min_growth_fraction))
    return 1;
  if (!(parameters.min_growth_fraction >= 0.0 && parameters.min_growth_fraction < 1.0))
    return pcl_sq_tools::fail (kTool, "-min_growth must be a fraction in [0, 1)");
  int threads = 0;
  if (!parsePositive (argc, argv, "-seed_spacing", parameters.seed_spacing, 1, 1000) ||
      !parsePositive (argc, argv, "-seed_window", parameters.seed_window, 2, 100) ||
      !parsePositive (argc, argv, "-min_size", parameters.min_region_size, 1, 100000000) ||
      !parsePositive (argc, argv, "-stages", parameters.max_stages, 1, 10000) ||
      !parsePositive (argc, argv, "-reseed", parameters.reseed_passes, 0, 100) ||
      !parsePositive (argc, argv, "-threads", threads, 0, 1024) ||
      !parsePositive (argc, argv, "-smooth", parameters.smooth_radius, 0, 50))
    return 1;
  if (!pcl_sq_tools::parseOption (argc, argv, "-smooth_sigma", parameters.smooth_range_sigma))
    return 1;
  if (!(parameters.smooth_range_sigma > 0.0) || !std::isfinite (parameters.smooth_range_sigma))
    return pcl_sq_tools::fail (kTool, "-smooth_sigma must be a positive number of depth steps");
  if (find_argument (argc, argv, "-smooth_sigma") >= 0 && parameters.smooth_radius == 0)
    print_warn ("Note: -smooth_sigma has no effect without -smooth R (R > 0).\n");
  pcl_sq_tools::DepthPriorOptions depth_prior;
  if (!pcl_sq_tools::parseDepthPriorOptions (argc, argv, kTool, depth_prior))
    return 1;
  std::string families_arg = "plane,superquadric";
  parse_argument (argc, argv, "-families", families_arg);
  if (families_arg != "superquadric" && families_arg != "plane,superquadric")
    return pcl_sq_tools::fail (kTool, "-families must be 'plane,superquadric' or 'superquadric'");
  sq::SuperquadricSegmentation<pcl::PointXYZ> segmentation;
  segmentation.setFamilies (pcl_sq_tools::segmentationFamilies (depth_prior, families_arg == "superquadric"));
  if (threads > 0)
    omp_set_num_threads (threads);

  pcl_sq_tools::Stage loading ("Loading", in_path);
  pcl_sq_tools::LoadedCloud loaded;
  if (!pcl_sq_tools::loadCloud (in_path, loaded))
    return 1;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  pcl::fromPCLPointCloud2 (loaded.blob, *cloud);
  cloud->sensor_origin_ = loaded.origin; // the depth (for the quantisation detection) is along the sensor's z axis
  cloud->sensor_orientation_ = loaded.orientation;
  loading.done (std::to_string (loaded.blob.width) + "x" + std::to_string (loaded.blob.height) + " points");
  if (cloud->empty ())
    return pcl_sq_tools::fail (kTool, "'" + in_path + "' has no points");
  if (!cloud->isOrganized ())
    return pcl_sq_tools::fail (kTool, "'" + in_path + "' is not organized (HEIGHT = 1): recover-and-select needs a "
                                      "range image (an organized cloud, WIDTH x HEIGHT, NaN where nothing was seen)");

  pcl_sq_tools::Stage segmenting ("Segmenting");
  print_info ("\n");
  segmentation.setInputCloud (cloud);
  segmentation.setParameters (parameters);
  const auto segment_start = std::chrono::steady_clock::now ();
  segmentation.setProgressCallback ([segment_start] (const sq::RecoverAndSelectProgress &p) {
    const double ms =
        std::chrono::duration<double, std::milli> (std::chrono::steady_clock::now () - segment_start).count ();
    std::fprintf (stderr, "  %-10s stage %3d: %6zu descriptions, %8zu points explained  (%8.1f ms)\n",
                  p.stage.c_str (), p.iteration, p.descriptions, p.points_explained, ms);
  });
  std::vector<pcl::PointIndices> clusters;
  std::vector<sq::SuperquadricPart> parts;
  if (!segmentation.segment (clusters, parts))
    return pcl_sq_tools::fail (kTool, "segmentation failed (see the message above)");
  std::size_t superquadrics = 0;
  for (const auto &part : parts)
    superquadrics += part.type == sq::PartModelType::SUPERQUADRIC;
  segmenting.done (std::to_string (parts.size ()) + " parts (" + std::to_string (superquadrics) +
                   " superquadrics, " + std::to_string (parts.size () - superquadrics) + " planes), threshold " +
                   std::to_string (segmentation.getUsedDistanceThreshold ()) + ", noise " +
                   std::to_string (segmentation.getNoiseEstimate ()) +
                   (segmentation.getDepthStep () > 0.0
                        ? ", quantised depth: step " + std::to_string (segmentation.getDepthStep ()) + " at the median depth"
                        : std::string ()) +
                   (segmentation.getSmoothedPointCount () > 0
                        ? ", smoothed " + std::to_string (segmentation.getSmoothedPointCount ()) + " points"
                        : std::string ()));
  if (parameters.smooth_radius == 0 && segmentation.getDepthStep () > segmentation.getUsedDistanceThreshold ())
    print_warn ("Note: the depth step at the median depth (%g) exceeds the distance threshold (%g): smooth surfaces "
                "come out as terraces and split into many parts; -smooth 3 smooths the steps first.\n",
                segmentation.getDepthStep (), segmentation.getUsedDistanceThreshold ());

  pcl_sq_tools::Stage saving ("Saving", labels_path + " " + parts_path);
  // labels.pcd: every input field, an existing 'label' renamed, plus the new 'label'.
  pcl::PCLPointCloud2 input = loaded.blob;
  for (auto &field : input.fields)
    if (field.name == "label")
      field.name = "input_label";
  pcl::PointCloud<pcl::Label> label_cloud;
  label_cloud.width = cloud->width;
  label_cloud.height = cloud->height;
  label_cloud.resize (cloud->size ());
  const std::vector<std::uint32_t> &labels = segmentation.getLabels ();
  for (std::size_t i = 0; i < labels.size (); ++i)
    label_cloud[i].label = labels[i];
  pcl::PCLPointCloud2 label_blob, output;
  pcl::toPCLPointCloud2 (label_cloud, label_blob);
  if (!pcl::concatenateFields (input, label_blob, output))
    return pcl_sq_tools::fail (kTool, "cannot add the label field to the input's fields");
  // All outputs or none: each is written to a temporary beside it (the snapshot is rendered from the temporary
  // labels and parts), then all are renamed over their destinations; on any failure the temporaries are removed
  // and every previous output is left as it was.
  std::string error;
  sq::AtomicFileSet written;
  const std::string labels_tmp = written.add (labels_path);
  const std::string parts_tmp = written.add (parts_path);
  if (!sq::savePCDFileAtomic (labels_tmp, output, loaded.origin, loaded.orientation, error) ||
      !sq::saveSuperquadricPCD (parts_tmp, parts, error))
    return pcl_sq_tools::fail (kTool, error);
  if (!label_image_path.empty () && !writeLabelImage (written.add (label_image_path), *cloud, labels, error))
    return pcl_sq_tools::fail (kTool, "cannot write " + label_image_path + ": " + error);
  saving.done ();

  if (!render_path.empty ())
  {
    pcl_sq_tools::Stage rendering ("Rendering", render_path);
    print_info ("\n");
    if (pcl_sq_tools::runSiblingRenderer (labels_tmp, parts_tmp, written.add (render_path), {"-focus", "all"}) != 0)
      return pcl_sq_tools::fail (kTool, "pcl_sq_render could not write " + render_path +
                                            "; no output was written (the names above are temporaries): run again "
                                            "with a usable display, or without -render");
    rendering.done ();
  }
  if (!written.commit (error))
    return pcl_sq_tools::fail (kTool, error);
  return 0;
}
