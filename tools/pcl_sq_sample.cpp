/*
 * pcl_sq_sample: point clouds sampled from the superquadrics of a superquadric PCD file.
 */
#include "option_table.h"
#include "tool_common.h"

#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/io/superquadric_io.h>
#include <pcl/superquadric/common/surface_sampling.h>

#include <pcl/console/print.h>
#include <pcl/console/time.h>
#include <pcl/point_types.h>

#include <cmath>
#include <random>
#include <sstream>

using namespace pcl::console;
namespace sq = pcl::superquadric;

namespace
{
const char *const kTool = "pcl_sq_sample";

} // namespace

int
main (int argc, char **argv)
{
  int points = 2000;
  std::string view = "full";
  double noise = 0.0, outliers = 0.0;
  int seed = 1;
  Eigen::Vector3d given_viewpoint = Eigen::Vector3d::Zero ();
  pcl_sq_tools::OptionTable table (kTool, "Sample point clouds from superquadrics (x y z label; label = the part's "
                                          "label).\n\nUsage: pcl_sq_sample sq.pcd out.pcd [options]\n");
  table.section ("Options:");
  table.add ("-points", "N", points, "points per superquadric, before the view is applied", 1, 10000000);
  table.custom ("-view", "V", "full, or one-sided: the points whose normal faces the viewpoint", view,
                [&view] (const std::string &text, std::string &why) {
                  if (text != "full" && text != "one-sided")
                  {
                    why = "must be 'full' or 'one-sided'";
                    return false;
                  }
                  view = text;
                  return true;
                });
  table.custom ("-viewpoint", "x,y,z", "sensor position for -view one-sided, stored as the PCD's sensor origin",
                "5 x the largest size along -z",
                [&given_viewpoint] (const std::string &text, std::string &why) {
                  std::stringstream ss (text);
                  std::vector<double> v;
                  for (std::string item; std::getline (ss, item, ',');)
                  {
                    char *end = nullptr;
                    const double x = std::strtod (item.c_str (), &end);
                    if (item.empty () || *end != '\0' || !std::isfinite (x))
                      break;
                    v.push_back (x);
                  }
                  if (v.size () != 3 || text.back () == ',')
                  {
                    why = "takes three finite numbers x,y,z, got '" + text + "'";
                    return false;
                  }
                  given_viewpoint = Eigen::Vector3d (v[0], v[1], v[2]);
                  return true;
                });
  table.add ("-noise", "S", noise, "Gaussian noise, standard deviation per coordinate, cloud units", 0.0);
  table.add ("-outliers", "R", outliers, "fraction of outliers in the output, in [0, 0.95): label 0, uniform in 1.5 x "
                                         "the bounding box", 0.0);
  table.add ("-seed", "S", seed, "random seed; the same seed gives the same cloud", 0);
  if (const int status = table.handleHelp (argc, argv); status >= 0)
    return status;
  std::vector<std::string> files;
  if (!table.parse (argc, argv, files))
    return 1;
  if (files.size () != 2 || !pcl_sq_tools::hasExtension (files[0], ".pcd") ||
      !pcl_sq_tools::hasExtension (files[1], ".pcd"))
    return pcl_sq_tools::fail (kTool, "expected exactly two .pcd files: sq.pcd out.pcd (see -h)");
  if (!(outliers < 0.95))
    return pcl_sq_tools::fail (kTool, "-outliers must be in [0, 0.95)");
  if (!pcl_sq_tools::checkNotOverwritingInputs (files[1], {files[0]}))
    return 1;

  pcl_sq_tools::Stage loading ("Loading", files[0]);
  std::vector<sq::SuperquadricPart> parts;
  std::string error;
  if (!sq::loadSuperquadricPCD (files[0], parts, error))
    return pcl_sq_tools::fail (kTool, error);
  loading.done (std::to_string (parts.size ()) + " parts");
  if (parts.empty ())
    return pcl_sq_tools::fail (kTool, "'" + files[0] + "' holds no superquadric");

  Eigen::Vector3d centre = Eigen::Vector3d::Zero ();
  double largest = 0.0;
  for (const auto &p : parts)
  {
    centre += p.model.getTranslation () / static_cast<double> (parts.size ());
    largest = std::max (largest, p.model.getSize ().maxCoeff ());
  }
  Eigen::Vector3d viewpoint = centre - Eigen::Vector3d::UnitZ () * 5.0 * largest;
  if (table.given ("-viewpoint"))
    viewpoint = given_viewpoint;

  pcl_sq_tools::Stage sampling ("Sampling");
  pcl::PointCloud<pcl::PointXYZL> cloud;
  std::mt19937 rng (static_cast<std::uint32_t> (seed));
  std::normal_distribution<double> gauss (0.0, 1.0);
  for (std::size_t k = 0; k < parts.size (); ++k)
  {
    if (parts[k].type != sq::PartModelType::SUPERQUADRIC)
      continue;
    const auto samples = sq::sampleSurfaceUniform (parts[k].model, static_cast<std::size_t> (points),
                                                   static_cast<std::uint32_t> (seed) * 7919u + static_cast<std::uint32_t> (k));
    for (const sq::SurfaceSample &s : samples)
    {
      if (view == "one-sided" && s.normal.dot (viewpoint - s.point) <= 0.0)
        continue;
      Eigen::Vector3d p = s.point;
      if (noise > 0.0)
        p += noise * Eigen::Vector3d (gauss (rng), gauss (rng), gauss (rng));
      pcl::PointXYZL q;
      q.getVector3fMap () = p.cast<float> ();
      q.label = parts[k].label;
      cloud.push_back (q);
    }
  }
  if (cloud.empty ())
    return pcl_sq_tools::fail (kTool, "no point is visible from the viewpoint");
  if (outliers > 0.0)
  {
    Eigen::Vector3f lo = cloud[0].getVector3fMap (), hi = lo;
    for (const auto &p : cloud)
    {
      lo = lo.cwiseMin (p.getVector3fMap ());
      hi = hi.cwiseMax (p.getVector3fMap ());
    }
    const Eigen::Vector3f mid = 0.5f * (lo + hi), half = 0.75f * (hi - lo);
    const auto n_out = static_cast<std::size_t> (std::round (outliers / (1.0 - outliers) * cloud.size ()));
    std::uniform_real_distribution<float> u (-1.0f, 1.0f);
    for (std::size_t i = 0; i < n_out; ++i)
    {
      pcl::PointXYZL q;
      q.getVector3fMap () = mid + Eigen::Vector3f (u (rng) * half[0], u (rng) * half[1], u (rng) * half[2]);
      q.label = 0;
      cloud.push_back (q);
    }
  }
  cloud.width = static_cast<std::uint32_t> (cloud.size ());
  cloud.height = 1;
  cloud.is_dense = true;
  cloud.sensor_origin_ = Eigen::Vector4f (viewpoint[0], viewpoint[1], viewpoint[2], 0.0f);
  sampling.done (std::to_string (cloud.size ()) + " points");

  pcl_sq_tools::Stage saving ("Saving", files[1]);
  if (!sq::savePCDFileAtomic (files[1], cloud, error))
    return pcl_sq_tools::fail (kTool, error);
  saving.done ();
  return 0;
}
