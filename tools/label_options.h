/*
 * Label options of pcl_sq_evaluate_segmentation (-ignore L1,L2,..., -gt_map none|divN and -merge A+B,...), parsed without
 * exceptions so that any text gets a clear answer (fuzzed by fuzz/fuzz_label_options.cpp).
 */
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace pcl_sq_tools
{
/** "none" (empty list) or comma-separated labels in [0, 2^32); false on anything else. */
bool
parseLabelList (const std::string &text, std::vector<std::uint32_t> &out);

/** "none" (an empty map) or "divN" with 1 <= N < 10^9 (label / N); false on anything else. */
bool
parseGtMap (const std::string &text, std::function<std::uint32_t (std::uint32_t)> &map);
/** "none" (an empty map) or comma-separated groups of two or more labels joined by '+', e.g. "3+7,4+8+9": the
  * labels of a group form one region. Fills \a out with label -> the group's first label (groups' first labels map
  * to themselves); false on anything else, or when a label appears twice. */
bool
parseLabelGroups (const std::string &text, std::map<std::uint32_t, std::uint32_t> &out);
} // namespace pcl_sq_tools
