/*
 * Example: simulate a range scan of a scene file and inspect its ground truth.
 *   simulate_scan data/scenes/table_primitives.json
 * Shows: loadSceneDescription (), renderScene () (OpenMP, deterministic) and the organized cloud with a
 * ground-truth label per pixel, plus the ground-truth parts.
 */
#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/simulation/scene_description.h>

#include <cmath>
#include <iostream>
#include <map>

int
main (int argc, char **argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: " << argv[0] << " scene.json\n";
    return 1;
  }
  pcl::superquadric::SceneDescription scene;
  std::string error;
  if (!pcl::superquadric::loadSceneDescription (argv[1], scene, error))
  {
    std::cerr << "cannot load scene: " << error << "\n";
    return 1;
  }
  pcl::superquadric::ScanResult scan;
  if (!pcl::superquadric::renderScene (scene, scan, error))
  {
    std::cerr << "cannot scan: " << error << "\n";
    return 1;
  }
  std::map<std::uint32_t, std::size_t> pixels;
  std::size_t hits = 0;
  for (const auto &p : scan.cloud)
    if (std::isfinite (p.x))
    {
      ++hits;
      ++pixels[p.label];
    }
  std::cout << scan.cloud.width << "x" << scan.cloud.height << " scan: " << hits << " hits, "
            << scan.parts.size () << " ground-truth parts\n";
  for (const auto &part : scan.parts)
    std::cout << "  label " << part.label << ": " << pixels[part.label] << " pixels, " << part.model.toString ()
              << "\n";
  return 0;
}
