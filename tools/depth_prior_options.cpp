/*
 * The segmenting tools' depth prior options (see depth_prior_options.h).
 */
#include "depth_prior_options.h"
#include "tool_common.h"

#include <pcl/superquadric/segmentation/part_model_families.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>

namespace pcl_sq_tools
{
void
printDepthPriorHelp ()
{
  using pcl::superquadric::SuperquadricFamily;
  pcl::console::print_info (
      "  -depth_prior W   weight of the prior on a superquadric part's depth along the line of sight\n"
      "                   in its final fit: it may not be deeper than -depth_ratio x the points'\n"
      "                   smaller half extent across the view (or than their own depth) without\n"
      "                   paying W x points x excess^2; 0 = off                         (default: %g)\n",
      SuperquadricFamily::kDefaultDepthPriorWeight);
  pcl::console::print_info (
      "  -depth_ratio R   the depth prior's cap across the view, times the points' smaller half\n"
      "                   extent there                                                  (default: %g)\n",
      SuperquadricFamily::kDefaultDepthPriorRatio);
  pcl::console::print_info (
      "  -silhouette W    weight of the prior on a superquadric part's extent across the line of sight\n"
      "                   in its final fit: it may not reach past its region's outline where the part\n"
      "                   visibly ends (the background seen past it, another part beginning) without\n"
      "                   paying W x points x excess^2; 0 = off                         (default: %g)\n",
      SuperquadricFamily::kDefaultSilhouettePriorWeight);
  pcl::console::print_info (
      "  -fit_free_space W  weight of the free space seen beside a superquadric part in its final fit:\n"
      "                   points along the rays of the pixels around its region, in front of what\n"
      "                   they saw, should lie outside it (W = 1: as heavy as its own points); 0 = off\n"
      "                   (both measured on the figurine sets, see the README)          (default: %g)\n",
      SuperquadricFamily::kDefaultFreeSpaceWeight);
}

bool
parseDepthPriorOptions (int argc, char **argv, const char *tool, DepthPriorOptions &options)
{
  using pcl::superquadric::SuperquadricFamily;
  options.weight = SuperquadricFamily::kDefaultDepthPriorWeight;
  options.ratio = SuperquadricFamily::kDefaultDepthPriorRatio;
  options.silhouette = SuperquadricFamily::kDefaultSilhouettePriorWeight;
  options.free_space = SuperquadricFamily::kDefaultFreeSpaceWeight;
  options.given = false;
  for (const char *name : {"-depth_prior", "-depth_ratio", "-silhouette", "-fit_free_space"})
    options.given = options.given || pcl::console::find_argument (argc, argv, name) >= 0;
  if (!parseOption (argc, argv, "-depth_prior", options.weight) ||
      !parseOption (argc, argv, "-depth_ratio", options.ratio) ||
      !parseOption (argc, argv, "-silhouette", options.silhouette) ||
      !parseOption (argc, argv, "-fit_free_space", options.free_space))
    return false;
  if (!(options.weight >= 0.0 && options.weight <= 1e6))
  {
    fail (tool, "-depth_prior must be a weight in [0, 1e6] (0 = off)");
    return false;
  }
  if (!(options.ratio > 0.0 && options.ratio <= 100.0))
  {
    fail (tool, "-depth_ratio must be in (0, 100]");
    return false;
  }
  if (!(options.silhouette >= 0.0 && options.silhouette <= 1e6))
  {
    fail (tool, "-silhouette must be a weight in [0, 1e6] (0 = off)");
    return false;
  }
  if (!(options.free_space >= 0.0 && options.free_space <= 1e6))
  {
    fail (tool, "-fit_free_space must be a weight in [0, 1e6] (0 = off)");
    return false;
  }
  return true;
}

std::vector<std::shared_ptr<const pcl::superquadric::PartModelFamily>>
segmentationFamilies (const DepthPriorOptions &options, bool superquadrics_only)
{
  auto superquadrics = std::make_shared<pcl::superquadric::SuperquadricFamily> ();
  superquadrics->setDepthPriorWeight (options.weight);
  superquadrics->setDepthPriorRatio (options.ratio);
  superquadrics->setSilhouettePriorWeight (options.silhouette);
  superquadrics->setFreeSpaceWeight (options.free_space);
  if (superquadrics_only)
    return {superquadrics};
  return {std::make_shared<pcl::superquadric::PlaneFamily> (), superquadrics};
}
} // namespace pcl_sq_tools
