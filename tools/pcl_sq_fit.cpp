/*
 * pcl_sq_fit: recover one superquadric from the finite points of a PCD file (or from one label's points).
 */
#include "depth_prior_options.h"
#include "option_table.h"
#include "tool_common.h"

#include <pcl/superquadric/common/cloud_conversion.h>
#include <pcl/superquadric/fitting/superquadric_fitting.h>
#include <pcl/superquadric/segmentation/part_model_families.h>
#include <pcl/superquadric/io/superquadric_io.h>
#include <pcl/superquadric/common/surface_sampling.h>
#include <pcl/superquadric/io/atomic_file.h>

#include <pcl/common/time.h>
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

} // namespace

int
main (int argc, char **argv)
{
  const sq::FitOptions defaults;
  std::string cost = "sb", surface_path;
  bool robust = false;
  int label = -1;
  double spacing = 0.0, min_epsilon = defaults.min_epsilon, max_epsilon = defaults.max_epsilon,
         max_size = defaults.max_size_factor;
  int iterations = defaults.max_iterations;
  pcl_sq_tools::DepthPriorOptions depth_prior;
  pcl_sq_tools::OptionTable table (
      kTool, "Recover one superquadric from the finite points of a cloud (Solina-Bajcsy fitting).\n\n"
             "Usage: pcl_sq_fit in.pcd out_sq.pcd [options]\n"
             "  out_sq.pcd: one PointSuperquadric (x y z a1 a2 a3 e1 e2 phi theta psi label support fit_error\n"
             "  model_type); outputs are written atomically and never over an input file.\n"
             "  -cost approx is the segmenter's final fit of a part: the approximate Euclidean distance (keeps\n"
             "  one-sided views round), restarts also from the solid behind a one-sided surface, the smallest of\n"
             "  equally good restarts, with the depth prior. The depth prior (seen from the cloud's sensor origin):\n"
             "  the solid may not be deeper than R x the points' smaller half extent across the view, or than\n"
             "  their own depth, without paying W x points x excess^2 (radial or approx cost only).\n");
  table.section ("Options:");
  table.flag ("-robust", robust, "outlier-robust fit (density filter + EM mixture model)");
  table.add ("-label", "N", label, "fit only the points whose 'label' field equals N", 0)
      .showDefault ("-label", "all points");
  table.add ("-surface", "F.pcd", surface_path,
             "also write the fitted surface as points with normals (x y z normal_* label)");
  table.add ("-spacing", "S", spacing, "point spacing of -surface, cloud units", 0.0)
      .showDefault ("-spacing", "1/50 of the largest size");
  table.custom ("-cost", "C", "sb (Solina-Bajcsy Eq. 4), radial (radial Euclidean distance) or approx (see above)",
                cost, [&cost] (const std::string &text, std::string &why) {
                  if (text != "sb" && text != "radial" && text != "approx")
                  {
                    why = "must be 'sb', 'radial' or 'approx'";
                    return false;
                  }
                  cost = text;
                  return true;
                });
  pcl_sq_tools::addDepthPriorOptions (table, depth_prior);
  table.showDefault ("-depth_prior", pcl_sq_tools::formatDefault (depth_prior.weight) +
                                         " with -cost approx, else 0");
  const pcl_sq_tools::OptionTable::Above positive {0.0};
  table.add ("-emin", "E", min_epsilon, "lower bound of the shape exponents e1, e2", positive, 10.0);
  table.add ("-emax", "E", max_epsilon, "upper bound of the shape exponents e1, e2 (>= -emin)", positive, 10.0);
  table.add ("-max_size", "F", max_size, "largest semi-axis, x the points' RMS radius about their centroid", 0.5, 1e6);
  table.add ("-iterations", "N", iterations, "maximum Levenberg-Marquardt iterations", 1, 100000);
  if (const int status = table.handleHelp (argc, argv); status >= 0)
    return status;
  std::vector<std::string> positional;
  if (!table.parse (argc, argv, positional))
    return 1;
  if (positional.size () != 2 || !pcl_sq_tools::hasExtension (positional[0], ".pcd") ||
      !pcl_sq_tools::hasExtension (positional[1], ".pcd"))
    return pcl_sq_tools::fail (kTool, "expected exactly two .pcd files: in.pcd out_sq.pcd (see -h)");
  const std::string &in_path = positional[0];
  const std::string &out_path = positional[1];

  sq::FitOptions options;
  if (cost == "radial")
    options.cost = sq::FitCost::RADIAL_DISTANCE;
  else if (cost == "approx")
    options = sq::SuperquadricFamily::finalFitOptions (); // the segmenter's final fit of a part
  options.robust = robust;
  // On by default only as the segmenter's final fit (-cost approx).
  const bool weight_given = table.given ("-depth_prior");
  options.depth_prior_weight = cost == "approx" || weight_given ? depth_prior.weight : 0.0;
  options.depth_prior_ratio = depth_prior.ratio;
  if (options.depth_prior_weight > 0.0 && cost == "sb")
    return pcl_sq_tools::fail (kTool, "-depth_prior needs a distance cost (-cost radial or -cost approx)");
  if (options.depth_prior_weight > 0.0 && options.robust && weight_given)
    print_warn ("Note: -depth_prior does not apply with -robust.\n");
  if (table.given ("-emin"))
    options.min_epsilon = min_epsilon;
  if (table.given ("-emax"))
    options.max_epsilon = max_epsilon;
  if (table.given ("-iterations"))
    options.max_iterations = iterations;
  if (table.given ("-max_size"))
    options.max_size_factor = max_size;
  if (!(options.max_epsilon >= options.min_epsilon)) // each in (0, 10] (the table)
    return pcl_sq_tools::fail (kTool, "need 0 < -emin <= -emax <= 10");
  const bool by_label = table.given ("-label");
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
