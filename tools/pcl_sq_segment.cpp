/*
 * pcl_sq_segment: recover-and-select segmentation of an organized range image into superquadric parts and planes.
 */
#include "depth_prior_options.h"
#include "option_table.h"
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
  sq::RecoverAndSelectParameters parameters;
  double threshold = 0.0;
  int threads = 0;
  std::string sensor_name = "auto", families = "plane,superquadric", render_path, label_image_path;
  pcl_sq_tools::DepthPriorOptions depth_prior;
  pcl_sq_tools::OptionTable options (
      kTool, "Segment an organized range image into superquadric parts and planes (recover-and-select).\n\n"
             "Usage: pcl_sq_segment in.pcd labels.pcd parts.pcd [options]\n"
             "  labels.pcd: the input with every field and its sensor pose, plus a uint32 'label' (0 = none;\n"
             "              an existing 'label' is kept as 'input_label'); parts.pcd: one PointSuperquadric per\n"
             "              part (docs/formats/superquadric_pcd_format.md). Lengths in the cloud's units.\n");
  options.section ("Options:");
  options.add ("-threshold", "D", threshold,
               "largest point-to-model distance; 0 = " + pcl_sq_tools::formatDefault (parameters.threshold_noise_factor) +
                   " x the estimated noise (docs/segmentation.md)",
               0.0);
  pcl_sq_tools::addSensorPresetOption (options, sensor_name);
  options.add ("-smooth", "R", parameters.smooth_radius, "smooth quantised depth first, radius R pixels; 0 = off", 0, 50);
  options.add ("-smooth_sigma", "S", parameters.smooth_range_sigma, "the smoothing's range sigma, in depth steps", 1e-9);
  options.add ("-min_size", "N", parameters.min_region_size, "smallest part kept, points", 1, 100000000);
  options.custom ("-families", "F", "plane,superquadric or superquadric (the seeds' family first)", families,
                  [&families] (const std::string &text, std::string &why) {
                    if (text != "superquadric" && text != "plane,superquadric")
                    {
                      why = "must be 'plane,superquadric' or 'superquadric'";
                      return false;
                    }
                    families = text;
                    return true;
                  });
  pcl_sq_tools::addDepthPriorOptions (options, depth_prior);
  options.add ("-seed_spacing", "P", parameters.seed_spacing, "distance between seed windows, pixels", 1, 1000);
  options.add ("-seed_window", "P", parameters.seed_window, "side of a seed window, pixels", 2, 100);
  options.add ("-stages", "N", parameters.max_stages, "largest number of growing stages", 1, 10000);
  options.add ("-min_growth", "F", parameters.min_growth_fraction,
               "a part stops growing when a stage adds under this fraction", 0.0, 0.999999);
  options.add ("-reseed", "N", parameters.reseed_passes, "re-seeding passes on what is left unexplained", 0, 100);
  options.add ("-threads", "N", threads, "OpenMP threads, 0 = all cores (the result does not depend on it)", 0, 1024);
  options.add ("-render", "F.png", render_path, "also write a snapshot with pcl_sq_render (needs a display or Xvfb)");
  options.add ("-label_image", "F.png", label_image_path, "also write the label image (a colour per part)");
  if (const int status = options.handleHelp (argc, argv); status >= 0)
    return status;
  std::vector<std::string> files;
  if (!options.parse (argc, argv, files))
    return 1;
  if (files.size () != 3)
    return pcl_sq_tools::fail (kTool, "expected three .pcd files: in.pcd labels.pcd parts.pcd (see -h)");
  for (const std::string &file : files)
    if (file.size () < 5 || file.compare (file.size () - 4, 4, ".pcd") != 0)
      return pcl_sq_tools::fail (kTool, "expected three .pcd files: in.pcd labels.pcd parts.pcd, got '" + file + "'");
  const std::string &in_path = files[0];
  const std::string &labels_path = files[1];
  const std::string &parts_path = files[2];
  if (labels_path == parts_path)
    return pcl_sq_tools::fail (kTool, "labels.pcd and parts.pcd must be different files");
  if (!pcl_sq_tools::checkNotOverwritingInputs (labels_path, {in_path}) ||
      !pcl_sq_tools::checkNotOverwritingInputs (parts_path, {in_path}) ||
      (!label_image_path.empty () && !pcl_sq_tools::checkNotOverwritingInputs (label_image_path, {in_path})))
    return 1;
  // -sensor sets the threshold and the smoothing; -threshold and -smooth override it.
  const pcl_sq_tools::SensorPreset sensor = pcl_sq_tools::sensorPreset (sensor_name, options.given ("-sensor"));
  parameters.distance_threshold = options.given ("-threshold") ? threshold : sensor.threshold;
  if (!options.given ("-smooth"))
    parameters.smooth_radius = sensor.smooth;
  if (options.given ("-smooth_sigma") && parameters.smooth_radius == 0)
    print_warn ("Note: -smooth_sigma has no effect without -smooth R (R > 0).\n");
  depth_prior.given = pcl_sq_tools::depthPriorGiven (options);
  sq::SuperquadricSegmentation<pcl::PointXYZ> segmentation;
  segmentation.setFamilies (pcl_sq_tools::segmentationFamilies (depth_prior, families == "superquadric"));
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
