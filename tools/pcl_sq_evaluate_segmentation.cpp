/*
 * pcl_sq_evaluate_segmentation: compare a segmentation (per-point labels) with the ground truth using the
 * Hoover et al. (1996) metrics: correct detection, over- and under-segmentation, missed and noise regions.
 */
#include "label_options.h"
#include "option_table.h"
#include "tool_common.h"

#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/segmentation/part_shape_evaluation.h>
#include <pcl/superquadric/segmentation/segmentation_evaluation.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include <pcl/console/print.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

using namespace pcl::console;
namespace sq = pcl::superquadric;

namespace
{
const char *const kTool = "pcl_sq_evaluate_segmentation";

std::string
joinLabels (const std::vector<std::uint32_t> &labels, const char *separator)
{
  std::string s;
  for (std::size_t i = 0; i < labels.size (); ++i)
    s += (i ? separator : "") + std::to_string (labels[i]);
  return s;
}

std::string
regionsJson (const std::vector<sq::HooverRegion> &regions)
{
  std::string s = "[";
  for (std::size_t i = 0; i < regions.size (); ++i)
  {
    const sq::HooverRegion &r = regions[i];
    s += std::string (i ? ",\n    " : "\n    ") + "{\"label\": " + std::to_string (r.label) +
         ", \"size\": " + std::to_string (r.size) + ", \"class\": \"" + sq::toString (r.classification) +
         "\", \"matched\": [" + joinLabels (r.matched, ", ") + "]}";
  }
  return s + (regions.empty () ? "]" : "\n  ]");
}

std::string
toJson (const sq::HooverResult &r, const std::string &gt_path, const std::string &seg_path,
        const sq::HooverOptions &options, const std::string &gt_map, const std::string &merge,
        const std::vector<sq::PartShapeComparison> &shapes)
{
  auto quoted = [] (const std::string &text) {
    std::string q = "\"";
    for (char c : text)
    {
      if (c == '"' || c == '\\')
        q += '\\';
      if (static_cast<unsigned char> (c) < 0x20)
      {
        char buf[8];
        std::snprintf (buf, sizeof (buf), "\\u%04x", c);
        q += buf;
        continue;
      }
      q += c;
    }
    return q + "\"";
  };
  char t[32];
  std::snprintf (t, sizeof (t), "%.15g", r.tolerance);
  char f[32];
  std::snprintf (f, sizeof (f), "%.15g", r.correct_fraction);
  std::string s = "{\n";
  s += "  \"ground_truth\": " + quoted (gt_path) + ",\n";
  s += "  \"segmentation\": " + quoted (seg_path) + ",\n";
  s += "  \"tolerance\": " + std::string (t) + ",\n";
  s += "  \"min_region_size\": " + std::to_string (options.min_region_size) + ",\n";
  s += "  \"ignore_labels\": [" + joinLabels (options.ignore_labels, ", ") + "],\n";
  s += "  \"gt_map\": " + quoted (gt_map) + ",\n";
  s += "  \"merge\": " + quoted (merge) + ",\n";
  s += "  \"gt_regions\": " + std::to_string (r.gt_regions) + ",\n";
  s += "  \"machine_regions\": " + std::to_string (r.machine_regions) + ",\n";
  s += "  \"correct\": " + std::to_string (r.correct) + ",\n";
  s += "  \"over\": " + std::to_string (r.over) + ",\n";
  s += "  \"under\": " + std::to_string (r.under) + ",\n";
  s += "  \"missed\": " + std::to_string (r.missed) + ",\n";
  s += "  \"noise\": " + std::to_string (r.noise) + ",\n";
  s += "  \"correct_fraction\": " + std::string (f) + ",\n";
  s += "  \"pixels\": " + std::to_string (r.pixels) + ",\n";
  s += "  \"ignored_pixels\": " + std::to_string (r.ignored_pixels) + ",\n";
  s += "  \"small_gt_regions\": " + std::to_string (r.small_gt_regions) + ",\n";
  s += "  \"unassigned_pixels\": " + std::to_string (r.unassigned_pixels) + ",\n";
  s += "  \"summary\": " + quoted (r.summary ()) + ",\n";
  s += "  \"part_shapes\": [";
  for (std::size_t i = 0; i < shapes.size (); ++i)
  {
    char b[256];
    std::snprintf (b, sizeof (b),
                   "%s{\"gt_label\": %u, \"machine_label\": %u, \"volume_ratio\": %.6g, \"size_ratio\": [%.6g, %.6g, %.6g]}",
                   i ? ",\n    " : "\n    ", shapes[i].gt_label, shapes[i].machine_label, shapes[i].volume_ratio,
                   shapes[i].size_ratio[0], shapes[i].size_ratio[1], shapes[i].size_ratio[2]);
    s += b;
  }
  s += std::string (shapes.empty () ? "]" : "\n  ]") + ",\n";
  s += "  \"gt\": " + regionsJson (r.gt) + ",\n";
  s += "  \"machine\": " + regionsJson (r.machine) + "\n}\n";
  return s;
}
} // namespace

int
main (int argc, char **argv)
{
  sq::HooverOptions options;
  int min_size = static_cast<int> (options.min_region_size);
  std::string json_path, parts_path, gt_parts_path, gt_map = "none", merge = "none";
  std::map<std::uint32_t, std::uint32_t> groups;
  pcl_sq_tools::OptionTable table (
      kTool, "Compare a segmentation with the ground truth (Hoover et al., IEEE PAMI 18(7), 1996): correct\n"
             "detections, over-segmentations, under-segmentations, missed and noise regions.\n\n"
             "Usage: pcl_sq_evaluate_segmentation gt.pcd labels.pcd [options]\n"
             "  Both files need a 'label' field and the same WIDTH x HEIGHT (one label per pixel, same order);\n"
             "  machine label 0 is 'unassigned', not a region. Prints a table of the ground-truth regions and, last,\n"
             "  the summary line: hoover T=0.80: gt G, machine M, correct C, over O, under U, missed X, noise N\n");
  table.section ("Options:");
  table.add ("-T", "T", options.tolerance, "tolerance, 0.5 < T <= 1", pcl_sq_tools::OptionTable::Above {0.5}, 1.0);
  table.add ("-min_size", "N", min_size, "drop ground-truth regions with fewer pixels, and their pixels", 0);
  table.custom ("-ignore", "L1,L2,...",
                "raw ground-truth labels that are not regions, dropped from both; none: keep all",
                joinLabels (options.ignore_labels, ","), [&options] (const std::string &text, std::string &why) {
                  if (pcl_sq_tools::parseLabelList (text, options.ignore_labels))
                    return true;
                  why = "needs comma-separated non-negative labels (or 'none'), got '" + text + "'";
                  return false;
                });
  table.custom ("-gt_map", "none|divN", "map ground-truth labels before forming regions, e.g. div10: label / 10",
                gt_map, [&options, &gt_map] (const std::string &text, std::string &why) {
                  if (pcl_sq_tools::parseGtMap (text, options.gt_label_map))
                  {
                    gt_map = text;
                    return true;
                  }
                  why = "must be 'none' or 'divN' with N >= 1 (e.g. div10), got '" + text + "'";
                  return false;
                });
  table.custom ("-merge", "A+B,C+D+E", "ground-truth labels (raw, before -gt_map) that count as one region", merge,
                [&groups, &merge] (const std::string &text, std::string &why) {
                  if (pcl_sq_tools::parseLabelGroups (text, groups))
                  {
                    merge = text;
                    return true;
                  }
                  why = "must be 'none' or comma-separated groups of two or more distinct labels joined by '+' "
                        "(e.g. 3+7,4+8), no label in two groups, got '" + text + "'";
                  return false;
                });
  table.add ("-parts", "P.pcd", parts_path,
             "the segmentation's superquadrics (labels as in labels.pcd); with -gt_parts");
  table.add ("-gt_parts", "G.pcd", gt_parts_path,
             "the truth's (labels of gt.pcd): volume, semi-axes / true of each correct detection; no -gt_map, -merge");
  table.add ("-json", "out.json", json_path, "also write the counts and per-region classifications as JSON");
  if (const int status = table.handleHelp (argc, argv); status >= 0)
    return status;
  std::vector<std::string> files;
  if (!table.parse (argc, argv, files))
    return 1;
  const bool want_parts = table.given ("-parts");
  if (want_parts != table.given ("-gt_parts"))
    return pcl_sq_tools::fail (kTool, "-parts and -gt_parts go together, each with a superquadric PCD file");
  if (files.size () != 2 || !pcl_sq_tools::hasExtension (files[0], ".pcd") ||
      !pcl_sq_tools::hasExtension (files[1], ".pcd"))
    return pcl_sq_tools::fail (kTool, "expected exactly two .pcd files: gt.pcd labels.pcd (see -h)");
  const std::string &gt_path = files[0];
  const std::string &seg_path = files[1];
  options.min_region_size = static_cast<std::size_t> (min_size);
  if (!groups.empty ())
  {
    const std::function<std::uint32_t (std::uint32_t)> then = options.gt_label_map;
    options.gt_label_map = [groups, then] (std::uint32_t label) {
      const auto g = groups.find (label);
      const std::uint32_t joined = g != groups.end () ? g->second : label;
      return then ? then (joined) : joined;
    };
  }
  if (want_parts && (gt_map != "none" || merge != "none"))
    return pcl_sq_tools::fail (kTool, "-parts needs ground-truth regions that are single parts: not with -gt_map or "
                                      "-merge");
  std::vector<std::string> inputs {gt_path, seg_path};
  if (want_parts)
    inputs.insert (inputs.end (), {parts_path, gt_parts_path});
  if (!json_path.empty () && !pcl_sq_tools::checkNotOverwritingInputs (json_path, inputs))
    return 1;

  pcl_sq_tools::LoadedCloud gt, seg;
  for (auto [path, cloud] : {std::make_pair (&gt_path, &gt), std::make_pair (&seg_path, &seg)})
  {
    pcl_sq_tools::Stage loading ("Loading", *path);
    if (!pcl_sq_tools::loadCloud (*path, *cloud))
      return 1;
    if (!pcl_sq_tools::hasField (cloud->blob, "label"))
      return pcl_sq_tools::fail (kTool, "'" + *path + "' has no 'label' field");
    loading.done (std::to_string (cloud->blob.width) + " x " + std::to_string (cloud->blob.height) + " points");
  }
  if (gt.blob.width != seg.blob.width || gt.blob.height != seg.blob.height)
    return pcl_sq_tools::fail (kTool, "size mismatch: '" + gt_path + "' is " + std::to_string (gt.blob.width) +
                                          " x " + std::to_string (gt.blob.height) + ", '" + seg_path + "' is " +
                                          std::to_string (seg.blob.width) + " x " +
                                          std::to_string (seg.blob.height) + " (WIDTH x HEIGHT must match)");

  std::vector<sq::SuperquadricPart> machine_parts, gt_parts;
  if (want_parts)
    for (auto [path, parts] : {std::make_pair (&parts_path, &machine_parts), std::make_pair (&gt_parts_path, &gt_parts)})
    {
      pcl_sq_tools::Stage loading ("Loading", *path);
      std::string why;
      if (!sq::loadSuperquadricPCD (*path, *parts, why))
        return pcl_sq_tools::fail (kTool, why);
      loading.done (std::to_string (parts->size ()) + " parts");
    }

  pcl_sq_tools::Stage evaluating ("Evaluating");
  sq::HooverResult result;
  std::string error;
  if (!sq::evaluateSegmentation (gt.blob, seg.blob, options, result, error))
    return pcl_sq_tools::fail (kTool, error);
  evaluating.done (std::to_string (result.pixels) + " pixels counted, " + std::to_string (result.ignored_pixels) +
                   " ignored, " + std::to_string (result.small_gt_regions) + " small ground-truth regions dropped");

  const std::vector<sq::PartShapeComparison> shapes =
      want_parts ? sq::comparePartShapes (result, gt_parts, machine_parts) : std::vector<sq::PartShapeComparison> ();
  std::map<std::uint32_t, const sq::PartShapeComparison *> shape_of;
  for (const sq::PartShapeComparison &c : shapes)
    shape_of[c.gt_label] = &c;
  print_info ("\n  %10s %10s  %-7s  %-15s%s\n", "gt label", "pixels", "class", "machine regions",
              want_parts ? "  shape: volume, sorted semi-axes / true" : "");
  for (const sq::HooverRegion &r : result.gt)
  {
    std::string shape;
    if (const auto c = shape_of.find (r.label); c != shape_of.end ())
    {
      char b[96];
      std::snprintf (b, sizeof (b), "  %.2f  %.2f %.2f %.2f", c->second->volume_ratio, c->second->size_ratio[0],
                     c->second->size_ratio[1], c->second->size_ratio[2]);
      shape = b;
    }
    print_info ("  %10u %10zu  %-7s  %-15s%s\n", r.label, r.size, sq::toString (r.classification),
                r.matched.empty () ? "-" : joinLabels (r.matched, ",").c_str (), shape.c_str ());
  }
  std::vector<std::uint32_t> noise;
  for (const sq::HooverRegion &r : result.machine)
    if (r.classification == sq::HooverClass::NOISE)
      noise.push_back (r.label);
  if (!noise.empty ())
    print_info ("  noise machine regions: %s\n", joinLabels (noise, ",").c_str ());
  print_info ("  correct fraction %.4f, %zu unassigned pixels\n", result.correct_fraction,
              result.unassigned_pixels);
  if (want_parts)
  {
    std::vector<double> volume;
    for (const sq::PartShapeComparison &c : shapes)
      volume.push_back (c.volume_ratio);
    print_info ("  part shapes: %zu correct superquadric detections; volume / true volume median %.2f "
                "(10%%: %.2f, 90%%: %.2f)\n", shapes.size (), sq::quantile (volume, 0.5), sq::quantile (volume, 0.1),
                sq::quantile (volume, 0.9));
  }
  print_info ("\n");

  if (!json_path.empty ())
  {
    pcl_sq_tools::Stage saving ("Saving", json_path);
    const std::string text = toJson (result, gt_path, seg_path, options, gt_map, merge, shapes);
    const bool ok = sq::writeTextFileAtomically (json_path, text, error);
    if (!ok)
      return pcl_sq_tools::fail (kTool, error);
    saving.done ();
  }
  std::printf ("%s\n", result.summary ().c_str ());
  std::fflush (stdout);
  return 0;
}
