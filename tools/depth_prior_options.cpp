/*
 * The segmenting tools' depth prior options (see depth_prior_options.h).
 */
#include "depth_prior_options.h"
#include "option_table.h"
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
}

bool
parseDepthPriorOptions (int argc, char **argv, const char *tool, DepthPriorOptions &options)
{
  using pcl::superquadric::SuperquadricFamily;
  options.weight = SuperquadricFamily::kDefaultDepthPriorWeight;
  options.ratio = SuperquadricFamily::kDefaultDepthPriorRatio;
  options.given = false;
  for (const char *name : {"-depth_prior", "-depth_ratio"})
    options.given = options.given || pcl::console::find_argument (argc, argv, name) >= 0;
  if (!parseOption (argc, argv, "-depth_prior", options.weight) ||
      !parseOption (argc, argv, "-depth_ratio", options.ratio))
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
  return true;
}

void
addDepthPriorOptions (OptionTable &table, DepthPriorOptions &options)
{
  using pcl::superquadric::SuperquadricFamily;
  options.weight = SuperquadricFamily::kDefaultDepthPriorWeight;
  options.ratio = SuperquadricFamily::kDefaultDepthPriorRatio;
  options.given = false;
  table.add ("-depth_prior", "W", options.weight, "weight of the prior on a part's depth along the view, 0 = off",
             0.0, 1e6);
  table.add ("-depth_ratio", "R", options.ratio, "the depth prior's cap, x the points' half extent across the view",
             1e-9, 100.0);
}

bool
depthPriorGiven (const OptionTable &table)
{
  return table.given ("-depth_prior") || table.given ("-depth_ratio");
}

std::vector<std::shared_ptr<const pcl::superquadric::PartModelFamily>>
segmentationFamilies (const DepthPriorOptions &options, bool superquadrics_only)
{
  auto superquadrics = std::make_shared<pcl::superquadric::SuperquadricFamily> ();
  superquadrics->setDepthPriorWeight (options.weight);
  superquadrics->setDepthPriorRatio (options.ratio);
  if (superquadrics_only)
    return {superquadrics};
  return {std::make_shared<pcl::superquadric::PlaneFamily> (), superquadrics};
}
} // namespace pcl_sq_tools
