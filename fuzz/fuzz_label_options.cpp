/*
 * Fuzz target: pcl_sq_evaluate_segmentation's label options (-ignore list, -gt_map, -merge). The input is split
 * at the first two newlines: the -ignore text, the -gt_map text, then the -merge text.
 */
#include "label_options.h"

#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t *data, std::size_t size)
{
  const std::string text (reinterpret_cast<const char *> (data), size);
  const std::size_t nl = text.find ('\n');
  const std::string ignore = text.substr (0, nl);
  const std::string rest = nl == std::string::npos ? "" : text.substr (nl + 1);
  const std::size_t nl2 = rest.find ('\n');
  const std::string gt_map = rest.substr (0, nl2);
  const std::string merge = nl2 == std::string::npos ? "" : rest.substr (nl2 + 1);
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
  std::map<std::uint32_t, std::uint32_t> groups;
  if (pcl_sq_tools::parseLabelGroups (merge, groups))
  {
    if (merge != "none" && groups.size () < 2)
      std::abort (); // an accepted grouping other than "none" joins at least two labels
    for (const auto &entry : groups)
    {
      const auto first = groups.find (entry.second);
      if (first == groups.end () || first->second != entry.second)
        std::abort (); // every label maps to its group's first label, which maps to itself
    }
  }
  return 0;
}
