/*
 * Label options of pcl_sq_evaluate_segmentation (-ignore L1,L2,... and -gt_map none|divN), parsed without
 * exceptions so that any text gets a clear answer (fuzzed by fuzz/fuzz_label_options.cpp).
 */
#pragma once

#include <cstdint>
#include <functional>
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
} // namespace pcl_sq_tools
