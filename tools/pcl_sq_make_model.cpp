/*
 * pcl_sq_make_model: a one-part object model (JSON, docs/formats/object_model_format.md) from a fitted superquadric
 * (e.g. pcl_sq_fit of a single object's cloud), with constraint intervals around the fit.
 */
#include "option_table.h"
#include "tool_common.h"

#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/recognition/object_model_from_fit.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include <pcl/console/print.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>

using namespace pcl::console;
namespace sq = pcl::superquadric;

namespace
{
const char *const kTool = "pcl_sq_make_model";

} // namespace

int
main (int argc, char **argv)
{
  sq::SinglePartModelOptions options;
  int label = -1;
  pcl_sq_tools::OptionTable table (
      kTool, "Make a one-part object model for pcl_sq_recognize from a fitted superquadric.\n\n"
             "Usage: pcl_sq_make_model fit_sq.pcd model.json [options]\n"
             "  fit_sq.pcd: a superquadric set with one part (pcl_sq_fit's output), or pick one with -label;\n"
             "              its fit_error field (RMS radial distance) sets the verification threshold E.\n"
             "  The model has P = 1 (one real match), no joints and no distance constraints; it is written\n"
             "  atomically and never over an input file.\n");
  table.section ("Options:");
  table.add ("-name", "N", options.name, "object name");
  table.add ("-part", "N", options.part_name, "part name");
  table.custom ("-units", "mm|cm|m", "units of the fit", options.units,
                [&options] (const std::string &text, std::string &why) {
                  if (text != "mm" && text != "cm" && text != "m")
                  {
                    why = "must be mm, cm or m";
                    return false;
                  }
                  options.units = text;
                  return true;
                });
  table.add ("-label", "L", label, "the part of fit_sq.pcd with this label", 0).showDefault ("-label", "the only part");
  const pcl_sq_tools::OptionTable::Above positive {0.0};
  table.add ("-margin", "M", options.size_margin,
             "relative size margin: a' in [a'/(1+M), a'(1+M)], V in [V/(1+M)^3, V(1+M)^3]", positive);
  table.add ("-shape_margin", "M", options.shape_margin, "absolute margin on e'_1, e'_2", positive);
  table.add ("-extended_distance", "F", options.extended_distance_factor,
             "V' radius S = F x the largest semi-axis, 0 = no V'", 0.0);
  table.add ("-fit_error_factor", "F", options.fit_error_factor, "E = F x the fit's RMS distance ...", positive);
  table.add ("-min_fit_error", "F", options.min_fit_error_fraction, "... and at least F x the smallest semi-axis",
             0.0);
  if (const int status = table.handleHelp (argc, argv); status >= 0)
    return status;
  std::vector<std::string> positional;
  if (!table.parse (argc, argv, positional))
    return 1;
  const std::vector<std::string> pcds = pcl_sq_tools::withExtension (positional, ".pcd");
  const std::vector<std::string> jsons = pcl_sq_tools::withExtension (positional, ".json");
  if (pcds.size () != 1 || jsons.size () != 1 || positional.size () != 2)
    return pcl_sq_tools::fail (kTool, "expected fit_sq.pcd model.json (see -h)");
  const bool by_label = table.given ("-label");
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
