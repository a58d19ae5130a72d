/*
 * Fuzz target: pcl_sq_evaluate_segmentation's label options (-ignore list, -gt_map). The input is split at
 * the first newline: the -ignore text, then the -gt_map text.
 */
#include "label_options.h"

#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t *data, std::size_t size)
{
  const std::string text (reinterpret_cast<const char *> (data), size);
  const std::size_t nl = text.find ('\n');
  const std::string ignore = text.substr (0, nl);
  const std::string gt_map = nl == std::string::npos ? "" : text.substr (nl + 1);
  std::vector<std::uint32_t> labels;
  if (pcl_sq_tools::parseLabelList (ignore, labels) && ignore != "none" && labels.empty ())
    std::abort (); // an accepted list other than "none" has labels
  std::function<std::uint32_t (std::uint32_t)> map;
  if (pcl_sq_tools::parseGtMap (gt_map, map) && gt_map != "none")
  {
    if (!map)
      std::abort ();
    (void) map (0xffffffffu);
  }
  return 0;
}
