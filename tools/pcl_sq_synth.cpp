/*
 * pcl_sq_synth: simulate a structured-light range scan of a JSON scene (objects, superquadrics, boxes, table)
 * with ground truth.
 */
#include "option_table.h"
#include "tool_common.h"

#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/simulation/scene_description.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include <pcl/console/print.h>
#include <pcl/console/time.h>

#include <cstdio>
#include <fstream>

using namespace pcl::console;
namespace sq = pcl::superquadric;

namespace
{
const char *const kTool = "pcl_sq_synth";

/** What the help says about the scene's defaults and the outputs, from the library's defaults. */
std::string
usage ()
{
  const sq::SensorDescription d;
  const sq::KinectDepthModel k;
  char text[2048];
  std::snprintf (
      text, sizeof (text),
      "Simulate a range scan (structured-light scanner, one ray per pixel) of a JSON scene, with ground truth.\n\n"
      "Usage: pcl_sq_synth scene.json out.pcd [options]\n\n"
      "Scene defaults (docs/formats/scene_format.md): %dx%d pixels, sensor at (%g, %g, %g) looking at (%g, %g, %g),\n"
      "fov %g deg, max range %g, units mm, no noise, no shadows, ideal parts, seed 1.\n"
      "With \"sensor\": {\"model\": \"kinect\"} (metres): 640x480, fov 57.8 deg, depth noise %g z^2, disparity\n"
      "quantised to %g px (focal %g px, baseline %g), depth in [%g, %g], edge pixels (jump > %g z) dropped,\n"
      "projector shadows on.\n"
      "out.pcd is an organized PointXYZL cloud (width x height, NaN = no hit, binary compressed) in world\n"
      "coordinates with the sensor pose in its header; label 0 = background/table, object o part p = o*100+p+1,\n"
      "free superquadric s = 100000+s+1, box b = 200000+b+1. Outputs are written atomically and never over an\n"
      "input file.\n",
      d.width, d.height, d.position.x (), d.position.y (), d.position.z (), d.look_at.x (), d.look_at.y (),
      d.look_at.z (), d.fov_deg, d.max_range, k.sigma_coefficient, k.disparity_step_px, k.focal_px, k.baseline,
      k.min_depth, k.max_depth, k.edge_jump);
  return text;
}
} // namespace

int
main (int argc, char **argv)
{
  std::string gt_path, gt_json_path;
  int threads = 0;
  pcl_sq_tools::OptionTable table (kTool, usage ());
  table.section ("Options:");
  table.add ("-gt", "F.pcd", gt_path, "also write the ground-truth parts as a superquadric PCD")
      .showDefault ("-gt", "none");
  table.add ("-gt_json", "F.json", gt_json_path,
             "also write the JSON ground truth: objects, poses, joint angles, labels")
      .showDefault ("-gt_json", "none");
  table.add ("-threads", "N", threads, "OpenMP threads; the output does not depend on N", 1, 1024)
      .showDefault ("-threads", "all cores");
  if (const int status = table.handleHelp (argc, argv); status >= 0)
    return status;
  std::vector<std::string> positional;
  if (!table.parse (argc, argv, positional))
    return 1;
  if (positional.size () != 2 || !pcl_sq_tools::hasExtension (positional[0], ".json") ||
      !pcl_sq_tools::hasExtension (positional[1], ".pcd"))
    return pcl_sq_tools::fail (kTool, "expected exactly: scene.json out.pcd (see -h)");
  const std::string &scene_path = positional[0];
  const std::string &out_path = positional[1];
  if (!gt_path.empty () && !pcl_sq_tools::hasExtension (gt_path, ".pcd"))
    return pcl_sq_tools::fail (kTool, "-gt must name a .pcd file");
  if (!gt_json_path.empty () && !pcl_sq_tools::hasExtension (gt_json_path, ".json"))
    return pcl_sq_tools::fail (kTool, "-gt_json must name a .json file");
  std::vector<std::string> outputs {out_path};
  if (!gt_path.empty ())
    outputs.push_back (gt_path);
  if (!gt_json_path.empty ())
    outputs.push_back (gt_json_path);
  for (std::size_t i = 0; i < outputs.size (); ++i)
    for (std::size_t j = i + 1; j < outputs.size (); ++j)
      if (outputs[i] == outputs[j])
        return pcl_sq_tools::fail (kTool, "the same output file is given twice: '" + outputs[i] + "'");

  TicToc tt;
  tt.tic ();
  print_highlight ("Loading ");
  print_value ("%s ", scene_path.c_str ());
  sq::SceneDescription scene;
  std::string error;
  if (!sq::loadSceneDescription (scene_path, scene, error))
    return pcl_sq_tools::fail (kTool, error);
  // Never overwrite the scene or a model file it uses.
  std::vector<std::string> inputs {scene_path};
  for (const sq::SceneObject &o : scene.objects)
    inputs.push_back (o.model_path);
  for (const std::string &out : outputs)
    if (!pcl_sq_tools::checkNotOverwritingInputs (out, inputs))
      return 1;
  print_info ("[done, ");
  print_value ("%g", tt.toc ());
  print_info (" ms : %zu objects, %zu superquadrics, %zu boxes, %zu planes, realism %s]\n", scene.objects.size (),
              scene.superquadrics.size (), scene.boxes.size (), scene.planes.size (), scene.realism_name.c_str ());

  tt.tic ();
  print_highlight ("Scanning ");
  sq::RangeScanner scanner;
  sq::ScanResult result;
  if (!scanner.setScene (scene, error) || !scanner.scan (result, error, threads))
    return pcl_sq_tools::fail (kTool, error);
  std::size_t finite = 0;
  for (const auto &p : result.cloud.points)
    finite += std::isfinite (p.x) ? 1 : 0;
  print_info ("[done, ");
  print_value ("%g", tt.toc ());
  print_info (" ms : %ux%u pixels, %zu hits (%zu on planes), %zu shadowed, %zu parts", result.cloud.width,
              result.cloud.height, finite, result.plane_pixels, result.shadowed_pixels, result.parts.size ());
  if (scene.sensor.model == sq::SensorModel::KINECT)
    print_info (", %zu edge pixels and %zu out of depth range dropped", result.edge_pixels,
                result.out_of_range_pixels);
  print_info ("]\n");

  tt.tic ();
  print_highlight ("Saving ");
  print_value ("%s ", out_path.c_str ());
  // All outputs or none: written to temporaries beside them, then all renamed (see sq::AtomicFileSet).
  sq::AtomicFileSet written;
  if (!sq::savePCDFileAtomic (written.add (out_path), result.cloud, error))
    return pcl_sq_tools::fail (kTool, error);
  if (!gt_path.empty () && !sq::saveSuperquadricPCD (written.add (gt_path), result.parts, error))
    return pcl_sq_tools::fail (kTool, error);
  if (!gt_json_path.empty ())
  {
    const std::string text = sq::groundTruthToJson (scene, result);
    if (!sq::writeTextFileAtomically (written.add (gt_json_path), text, error))
      return pcl_sq_tools::fail (kTool, error);
  }
  if (!written.commit (error))
    return pcl_sq_tools::fail (kTool, error);
  print_info ("[done, ");
  print_value ("%g", tt.toc ());
  print_info (" ms]\n");
  return 0;
}
