/*
 * The segmenting tools' options of a part's final fit seen from one side: -depth_prior W, -depth_ratio R (the
 * superquadric family's prior on the depth of a part along the line of sight, pcl::superquadric::DepthPrior).
 * Shared by pcl_sq_segment, pcl_sq_recognize (raw range images) and
 * pcl_sq_learn_model (its own segmentation).
 */
#pragma once

#include <pcl/superquadric/segmentation/part_model.h>

#include <memory>
#include <vector>

namespace pcl_sq_tools
{
class OptionTable;

/** -depth_prior and -depth_ratio as given (the family's defaults when absent). */
struct DepthPriorOptions
{
  double weight;
  double ratio;
  /** True when any of the options was given. */
  bool given {false};
};

/** Adds -depth_prior W and -depth_ratio R to \a table (values checked), read into \a options, which start from the
  * superquadric family's defaults; options.given is set by depthPriorGiven (). */
void
addDepthPriorOptions (OptionTable &table, DepthPriorOptions &options);

/** True when -depth_prior or -depth_ratio was given. */
bool
depthPriorGiven (const OptionTable &table);

/** The segmenter's families with those options: planes (unless \a superquadrics_only) and superquadrics. */
std::vector<std::shared_ptr<const pcl::superquadric::PartModelFamily>>
segmentationFamilies (const DepthPriorOptions &options, bool superquadrics_only = false);
} // namespace pcl_sq_tools
