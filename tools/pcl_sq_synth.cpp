/*
 * pcl_sq_synth: simulate a structured-light range scan of a JSON scene (objects, superquadrics, boxes, table)
 * with ground truth.
 */
#include "tool_common.h"

#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/simulation/scene_description.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>

#include <fstream>

using namespace pcl::console;
namespace sq = pcl::superquadric;

namespace
{
const char *const kTool = "pcl_sq_synth";

void
printHelp (const char *name)
{
  const sq::SensorDescription d;
  print_info ("Simulate a range scan (structured-light scanner, one ray per pixel) of a JSON scene, with ground truth.\n\n"
              "Usage: %s scene.json out.pcd [options]\n\n", name);
  print_info ("Options:\n");
  print_info ("  -gt F.pcd          also write the ground-truth parts as a superquadric PCD     (default: none)\n");
  print_info ("  -gt_json F.json    also write the JSON ground truth: objects, poses, joint angles, labels (default: none)\n");
  print_info ("  -threads N         OpenMP threads; the output does not depend on N   (default: all cores)\n");
  print_info ("  -h                 this help\n\n");
  print_info ("Scene defaults (docs/scene_format.md): %dx%d pixels, sensor at (%g, %g, %g) looking at (%g, %g, %g),\n"
              "fov %g deg, max range %g, units mm, no noise, no shadows, ideal parts, seed 1.\n",
              d.width, d.height, d.position.x (), d.position.y (), d.position.z (), d.look_at.x (), d.look_at.y (),
              d.look_at.z (), d.fov_deg, d.max_range);
  const sq::KinectDepthModel k;
  print_info ("With \"sensor\": {\"model\": \"kinect\"} (metres): 640x480, fov 57.8 deg, depth noise %g z^2, disparity\n"
              "quantised to %g px (focal %g px, baseline %g), depth in [%g, %g], edge pixels (jump > %g z) dropped,\n"
              "projector shadows on.\n",
              k.sigma_coefficient, k.disparity_step_px, k.focal_px, k.baseline, k.min_depth, k.max_depth, k.edge_jump);
  print_info ("out.pcd is an organized PointXYZL cloud (width x height, NaN = no hit, binary compressed) in world\n"
              "coordinates with the sensor pose in its header; label 0 = background/table, object o part p = o*100+p+1,\n"
              "free superquadric s = 100000+s+1, box b = 200000+b+1. Outputs are written atomically and never over an\n"
              "input file.\n");
}

bool
endsWith (const std::string &s, const std::string &suffix)
{
  return s.size () >= suffix.size () && s.compare (s.size () - suffix.size (), suffix.size (), suffix) == 0;
}
} // namespace

int
main (int argc, char **argv)
{
  if (argc < 2 || find_switch (argc, argv, "-h") || find_switch (argc, argv, "--help"))
  {
    printHelp (argv[0]);
    return argc < 2 ? 1 : 0;
  }
  std::string gt_path, gt_json_path;
  parse_argument (argc, argv, "-gt", gt_path);
  parse_argument (argc, argv, "-gt_json", gt_json_path);
  int threads = 0;
  if (find_switch (argc, argv, "-threads") && (parse_argument (argc, argv, "-threads", threads) < 0 || threads < 1 ||
                                               threads > 1024))
    return pcl_sq_tools::fail (kTool, "-threads must be an integer in [1, 1024]");
  if (find_switch (argc, argv, "-gt") && gt_path.empty ())
    return pcl_sq_tools::fail (kTool, "-gt needs a file name");
  if (find_switch (argc, argv, "-gt_json") && gt_json_path.empty ())
    return pcl_sq_tools::fail (kTool, "-gt_json needs a file name");
  // Positional arguments: everything that is not an option or an option's value.
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "-gt" || a == "-gt_json" || a == "-threads")
    {
      ++i;
      continue;
    }
    if (!a.empty () && a[0] == '-')
      return pcl_sq_tools::fail (kTool, "unknown option '" + a + "' (see -h)");
    positional.push_back (a);
  }
  if (positional.size () != 2 || !endsWith (positional[0], ".json") || !endsWith (positional[1], ".pcd"))
    return pcl_sq_tools::fail (kTool, "expected exactly: scene.json out.pcd (see -h)");
  const std::string &scene_path = positional[0];
  const std::string &out_path = positional[1];
  if (!gt_path.empty () && !endsWith (gt_path, ".pcd"))
    return pcl_sq_tools::fail (kTool, "-gt must name a .pcd file");
  if (!gt_json_path.empty () && !endsWith (gt_json_path, ".json"))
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
