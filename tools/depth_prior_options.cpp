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
