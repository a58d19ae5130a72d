/*
 * pcl_sq_make_model: a one-part object model (JSON, docs/object_model_format.md) from a fitted superquadric
 * (e.g. pcl_sq_fit of a single object's cloud), with constraint intervals around the fit.
 */
#include "tool_common.h"

#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/recognition/object_model_from_fit.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>

using namespace pcl::console;
namespace sq = pcl::superquadric;

namespace
{
const char *const kTool = "pcl_sq_make_model";

void
printHelp (const char *name)
{
  const sq::SinglePartModelOptions d;
  print_info ("Make a one-part object model for pcl_sq_recognize from a fitted superquadric.\n\n"
              "Usage: %s fit_sq.pcd model.json [options]\n\n", name);
  print_info ("  fit_sq.pcd: a superquadric set with one part (pcl_sq_fit's output), or pick one with -label;\n"
              "              its fit_error field (RMS radial distance) sets the verification threshold E.\n\n");
  print_info ("Options:\n");
  print_info ("  -name N                object name                                      (default: %s)\n", d.name.c_str ());
  print_info ("  -part N                part name                                        (default: %s)\n",
              d.part_name.c_str ());
  print_info ("  -units mm|cm|m         units of the fit                                 (default: %s)\n", d.units.c_str ());
  print_info ("  -label L               the part of fit_sq.pcd with this label           (default: the only part)\n");
  print_info ("  -margin M              relative size margin: a' in [a'/(1+M), a'(1+M)], V in [V/(1+M)^3, V(1+M)^3]\n"
              "                                                                         (default: %g)\n",
              d.size_margin);
  print_info ("  -shape_margin M        absolute margin on e'_1, e'_2                    (default: %g)\n", d.shape_margin);
  print_info ("  -extended_distance F   V' radius S = F x the largest semi-axis, 0 = no V' (default: %g)\n",
              d.extended_distance_factor);
  print_info ("  -fit_error_factor F    E = F x the fit's RMS distance ...               (default: %g)\n",
              d.fit_error_factor);
  print_info ("  -min_fit_error F       ... and at least F x the smallest semi-axis      (default: %g)\n",
              d.min_fit_error_fraction);
  print_info ("  -h                     this help\n\n");
  print_info ("The model has P = 1 (one real match), no joints and no distance constraints; it is written atomically\n"
              "and never over an input file.\n");
}
} // namespace

int
main (int argc, char **argv)
{
  if (const int status = pcl_sq_tools::handleHelp (argc, argv, printHelp); status >= 0)
    return status;
  const std::vector<std::string> pcds = pcl_sq_tools::filesWithExtension (argc, argv, ".pcd");
  const std::vector<std::string> jsons = pcl_sq_tools::filesWithExtension (argc, argv, ".json");
  if (pcds.size () != 1 || jsons.size () != 1)
    return pcl_sq_tools::fail (kTool, "expected fit_sq.pcd model.json (see -h)");
  sq::SinglePartModelOptions options;
  parse_argument (argc, argv, "-name", options.name);
  parse_argument (argc, argv, "-part", options.part_name);
  parse_argument (argc, argv, "-units", options.units);
  int label = -1;
  const bool by_label = find_argument (argc, argv, "-label") >= 0;
  if (!pcl_sq_tools::parseOption (argc, argv, "-label", label) ||
      !pcl_sq_tools::parseOption (argc, argv, "-margin", options.size_margin) ||
      !pcl_sq_tools::parseOption (argc, argv, "-shape_margin", options.shape_margin) ||
      !pcl_sq_tools::parseOption (argc, argv, "-extended_distance", options.extended_distance_factor) ||
      !pcl_sq_tools::parseOption (argc, argv, "-fit_error_factor", options.fit_error_factor) ||
      !pcl_sq_tools::parseOption (argc, argv, "-min_fit_error", options.min_fit_error_fraction))
    return 1;
  if (by_label && label < 0)
    return pcl_sq_tools::fail (kTool, "-label must be a non-negative integer");
  if (!pcl_sq_tools::checkNotOverwritingInputs (jsons[0], {pcds[0]}))
    return 1;

  pcl_sq_tools::Stage loading ("Loading", pcds[0]);
  std::vector<sq::SuperquadricPart> parts;
  std::string error;
  if (!sq::loadSuperquadricPCD (pcds[0], parts, error))
    return pcl_sq_tools::fail (kTool, error);
  loading.done (std::to_string (parts.size ()) + " part(s)");
  const sq::SuperquadricPart *chosen = nullptr;
  for (const sq::SuperquadricPart &p : parts)
    if (by_label ? p.label == static_cast<std::uint32_t> (label) : parts.size () == 1)
      chosen = &p;
  if (!chosen)
    return pcl_sq_tools::fail (kTool, by_label ? "no part with label " + std::to_string (label) + " in " + pcds[0]
                                               : pcds[0] + " must hold exactly one part (or use -label)");
  if (chosen->type != sq::PartModelType::SUPERQUADRIC)
    return pcl_sq_tools::fail (kTool, "the part is a plane, not a superquadric");

  pcl_sq_tools::Stage making ("Making the model");
  sq::ObjectModel model;
  if (!sq::makeSinglePartModel (chosen->model, chosen->fit_error, options, model, error))
    return pcl_sq_tools::fail (kTool, error);
  making.done ();
  const std::string json_text = sq::toJson (model);
  if (json_text.empty ())
    return pcl_sq_tools::fail (kTool, "cannot write the model as JSON");
  // Where the model came from, as the file's description (after "units"; not kept in memory by the reader).
  std::ostringstream description;
  description << "One-part model made by " << kTool << " from " << pcds[0] << ": fit "
              << chosen->model.toString () << ", RMS radial distance " << chosen->fit_error << "; sizes x/: "
              << 1.0 + options.size_margin << ", volume x/: (" << 1.0 + options.size_margin << ")^3, shapes +- "
              << options.shape_margin << ", V' radius " << options.extended_distance_factor
              << " x the largest semi-axis, E = max (" << options.fit_error_factor << " x RMS, "
              << options.min_fit_error_fraction << " x the smallest semi-axis), P = 1.";
  const nlohmann::ordered_json parsed = nlohmann::ordered_json::parse (json_text, nullptr, /*allow_exceptions=*/ false);
  if (parsed.is_discarded ())
    return pcl_sq_tools::fail (kTool, "cannot write the model as JSON");
  nlohmann::ordered_json with_description;
  for (auto it = parsed.begin (); it != parsed.end (); ++it)
  {
    with_description[it.key ()] = it.value ();
    if (it.key () == "units")
      with_description["description"] = description.str ();
  }
  const std::string text = with_description.dump (2) + "\n";
  print_info ("%s", text.c_str ());

  pcl_sq_tools::Stage saving ("Saving", jsons[0]);
  if (!sq::writeTextFileAtomically (jsons[0], text, error))
    return pcl_sq_tools::fail (kTool, error);
  saving.done ();
  return 0;
}
