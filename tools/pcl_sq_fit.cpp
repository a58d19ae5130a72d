/*
 * pcl_sq_fit: recover one superquadric from the finite points of a PCD file (or from one label's points).
 */
#include "depth_prior_options.h"
#include "tool_common.h"

#include <pcl/superquadric/common/cloud_conversion.h>
#include <pcl/superquadric/fitting/superquadric_fitting.h>
#include <pcl/superquadric/segmentation/part_model_families.h>
#include <pcl/superquadric/io/superquadric_io.h>
#include <pcl/superquadric/common/surface_sampling.h>
#include <pcl/superquadric/io/atomic_file.h>

#include <pcl/common/time.h>
#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>
#include <pcl/conversions.h>
#include <pcl/point_types.h>

#include <cmath>

using namespace pcl::console;
namespace sq = pcl::superquadric;

namespace
{
const char *const kTool = "pcl_sq_fit";

void
printHelp (const char *name)
{
  const sq::FitOptions d;
  print_info ("Recover one superquadric from the finite points of a cloud (Solina-Bajcsy fitting).\n\n"
              "Usage: %s in.pcd out_sq.pcd [options]\n\n", name);
  print_info ("Options:\n");
  print_info ("  -robust            outlier-robust fit (density filter + EM mixture model)   (default: off)\n");
  print_info ("  -label N           fit only the points whose 'label' field equals N          (default: all points)\n");
  print_info ("  -surface F.pcd     also write the fitted surface as points with normals (x y z normal_* label)\n");
  print_info ("  -spacing S         point spacing of -surface, cloud units      (default: 1/50 of the largest size)\n");
  print_info ("  -cost sb|radial|approx  Solina-Bajcsy Eq. 4, radial Euclidean distance, or the segmenter's fit: the\n"
              "                     approximate Euclidean distance (keeps one-sided views round), restarts also from\n"
              "                     the solid behind a one-sided surface, the smallest of equally good restarts, as in\n"
              "                     the final fit of a segmented part (default: sb)\n");
  print_info ("  -depth_prior W     weight of the prior on the depth along the line of sight from the cloud's\n"
              "                     sensor origin (the points are the side that faces it: the solid may not be\n"
              "                     deeper than -depth_ratio x their smaller half extent across the view, or their\n"
              "                     own depth, without paying W x points x excess^2); radial or approx cost only,\n"
              "                     0 = off (default: %g with -cost approx, as the segmenter's final fit; else 0)\n",
              sq::SuperquadricFamily::kDefaultDepthPriorWeight);
  print_info ("  -depth_ratio R     the depth prior's cap across the view, x the points' smaller half extent\n"
              "                     there                                                      (default: %g)\n",
              sq::SuperquadricFamily::kDefaultDepthPriorRatio);
  print_info ("  -emin E, -emax E   bounds of the shape exponents e1, e2              (default: %g, %g)\n",
              d.min_epsilon, d.max_epsilon);
  print_info ("  -max_size F        largest semi-axis, x the points' RMS radius about their centroid (default: %g)\n",
              d.max_size_factor);
  print_info ("  -iterations N      maximum Levenberg-Marquardt iterations                     (default: %d)\n",
              d.max_iterations);
  print_info ("  -h                 this help\n\n");
  print_info ("out_sq.pcd holds one PointSuperquadric (x y z a1 a2 a3 e1 e2 phi theta psi label support fit_error\n"
              "model_type); outputs are written atomically and never over an input file.\n");
}
} // namespace

int
main (int argc, char **argv)
{
  if (const int status = pcl_sq_tools::handleHelp (argc, argv, printHelp); status >= 0)
    return status;
  const std::vector<std::string> files = pcl_sq_tools::filesWithExtension (argc, argv, ".pcd");
  std::string surface_path;
  parse_argument (argc, argv, "-surface", surface_path);
  std::vector<std::string> positional;
  for (const std::string &f : files)
    if (f != surface_path)
      positional.push_back (f);
  if (positional.size () != 2)
    return pcl_sq_tools::fail (kTool, "expected exactly two .pcd files: in.pcd out_sq.pcd (see -h)");
  const std::string &in_path = positional[0];
  const std::string &out_path = positional[1];

  sq::FitOptions options;
  options.robust = find_switch (argc, argv, "-robust");
  std::string cost = "sb";
  parse_argument (argc, argv, "-cost", cost);
  if (cost == "radial")
    options.cost = sq::FitCost::RADIAL_DISTANCE;
  else if (cost == "approx")
  {
    options = sq::SuperquadricFamily::finalFitOptions (); // the segmenter's final fit of a part
    options.robust = find_switch (argc, argv, "-robust");
  }
  else if (cost != "sb")
    return pcl_sq_tools::fail (kTool, "-cost must be 'sb', 'radial' or 'approx'");
  pcl_sq_tools::DepthPriorOptions depth_prior;
  if (!pcl_sq_tools::parseDepthPriorOptions (argc, argv, kTool, depth_prior))
    return 1;
  // On by default only as the segmenter's final fit (-cost approx).
  const bool weight_given = find_argument (argc, argv, "-depth_prior") >= 0;
  options.depth_prior_weight = cost == "approx" || weight_given ? depth_prior.weight : 0.0;
  options.depth_prior_ratio = depth_prior.ratio;
  if (options.depth_prior_weight > 0.0 && cost == "sb")
    return pcl_sq_tools::fail (kTool, "-depth_prior needs a distance cost (-cost radial or -cost approx)");
  if (options.depth_prior_weight > 0.0 && options.robust && weight_given)
    print_warn ("Note: -depth_prior does not apply with -robust.\n");
  if (!pcl_sq_tools::parseOption (argc, argv, "-emin", options.min_epsilon) ||
      !pcl_sq_tools::parseOption (argc, argv, "-emax", options.max_epsilon) ||
      !pcl_sq_tools::parseOption (argc, argv, "-iterations", options.max_iterations) ||
      !pcl_sq_tools::parseOption (argc, argv, "-max_size", options.max_size_factor))
    return 1;
  if (!(options.max_size_factor >= 0.5) || !(options.max_size_factor <= 1e6))
    return pcl_sq_tools::fail (kTool, "-max_size must be in [0.5, 1e6]");
  if (!(options.min_epsilon > 0.0) || !(options.max_epsilon >= options.min_epsilon) || options.max_epsilon > 10.0)
    return pcl_sq_tools::fail (kTool, "need 0 < -emin <= -emax <= 10");
  if (options.max_iterations < 1 || options.max_iterations > 100000)
    return pcl_sq_tools::fail (kTool, "-iterations must be in [1, 100000]");
  int label = -1;
  const bool by_label = find_argument (argc, argv, "-label") >= 0;
  if (!pcl_sq_tools::parseOption (argc, argv, "-label", label))
    return 1;
  if (by_label && label < 0)
    return pcl_sq_tools::fail (kTool, "-label must be a non-negative integer");
  double spacing = 0.0;
  if (!pcl_sq_tools::parseOption (argc, argv, "-spacing", spacing))
    return 1;
  if (spacing < 0.0 || !std::isfinite (spacing))
    return pcl_sq_tools::fail (kTool, "-spacing must be positive");
  if (!pcl_sq_tools::checkNotOverwritingInputs (out_path, {in_path}) ||
      (!surface_path.empty () && !pcl_sq_tools::checkNotOverwritingInputs (surface_path, {in_path, out_path})))
    return 1;

  pcl_sq_tools::Stage loading ("Loading", in_path);
  pcl_sq_tools::LoadedCloud loaded;
  if (!pcl_sq_tools::loadCloud (in_path, loaded))
    return 1;
  pcl::PointCloud<pcl::PointXYZL> cloud;
  const bool has_label = pcl_sq_tools::hasField (loaded.blob, "label");
  if (by_label && !has_label)
    return pcl_sq_tools::fail (kTool, "-label given but '" + in_path + "' has no 'label' field");
  if (has_label)
    pcl::fromPCLPointCloud2 (loaded.blob, cloud);
  else
  {
    pcl::PointCloud<pcl::PointXYZ> xyz;
    pcl::fromPCLPointCloud2 (loaded.blob, xyz);
    pcl::copyPointCloud (xyz, cloud);
  }
  pcl::Indices indices;
  for (std::size_t i = 0; i < cloud.size (); ++i)
    if (!by_label || cloud[i].label == static_cast<std::uint32_t> (label))
      indices.push_back (static_cast<pcl::index_t> (i));
  const Eigen::Matrix3Xd points = sq::toPointMatrix (cloud, &indices);
  loading.done (std::to_string (cloud.size ()) + " points, " + std::to_string (points.cols ()) + " finite" +
                (by_label ? " with the label" : ""));
  if (points.cols () < sq::SuperquadricFitter::kMinimumPoints)
    return pcl_sq_tools::fail (kTool, "need at least 11 finite points to fit a superquadric, got " +
                                          std::to_string (points.cols ()));

  pcl_sq_tools::Stage fitting ("Fitting");
  sq::SuperquadricFitter fitter (options);
  fitter.setViewPoint (loaded.origin.head<3> ().cast<double> ());
  const sq::FitResult fit = fitter.fit (points);
  fitting.done (std::to_string (fit.iterations) + " iterations, " + (fit.converged ? "converged" : "not converged"));
  if (!fit.success)
    return pcl_sq_tools::fail (kTool, "cannot fit a superquadric: " + fit.message);
  print_info ("  %s\n  rms radial distance %g, volume %g\n", fit.model.toString ().c_str (), fit.rms_distance,
              fit.model.volume ());

  // The surface first: when it cannot be made, nothing is written.
  pcl::PointCloud<pcl::PointXYZLNormal> surface;
  const std::uint32_t part_label = by_label ? static_cast<std::uint32_t> (label) : 1u;
  if (!surface_path.empty ())
  {
    const std::size_t kMaxSurfacePoints = 2000000;
    const double step = spacing > 0.0 ? spacing : fit.model.getSize ().maxCoeff () / 50.0;
    const std::vector<sq::SurfaceSample> samples = sq::sampleSurfaceEqualDistance (fit.model, step, kMaxSurfacePoints);
    if (samples.size () >= kMaxSurfacePoints)
      return pcl_sq_tools::fail (kTool, "-spacing " + std::to_string (step) + " is too small for this superquadric: "
                                            "the surface would have more than 2,000,000 points");
    for (const sq::SurfaceSample &s : samples)
    {
      pcl::PointXYZLNormal p;
      p.getVector3fMap () = s.point.cast<float> ();
      p.getNormalVector3fMap () = s.normal.cast<float> ();
      p.label = part_label;
      p.curvature = 0.0f;
      surface.push_back (p);
    }
    surface.width = static_cast<std::uint32_t> (surface.size ());
    surface.height = 1;
    surface.sensor_origin_ = loaded.origin;
    surface.sensor_orientation_ = loaded.orientation;
  }

  pcl_sq_tools::Stage saving ("Saving", out_path);
  sq::SuperquadricPart part;
  part.model = fit.model;
  part.label = part_label;
  part.support = static_cast<std::uint32_t> (points.cols ());
  part.fit_error = static_cast<float> (fit.rms_distance);
  std::string error;
  if (!sq::saveSuperquadricPCD (out_path, {part}, error))
    return pcl_sq_tools::fail (kTool, error);
  if (!surface_path.empty () && !sq::savePCDFileAtomic (surface_path, surface, error))
    return pcl_sq_tools::fail (kTool, error);
  saving.done ();
  return 0;
}
