/*
 * Example: free-space reasoning over a range image.
 *   free_space_check data/scans/complex_scene02.pcd data/scans/complex_scene02.gt.pcd
 * Shows: FreeSpaceCheck built from an organized scan and its sensor origin (the PCD's VIEWPOINT), the fraction of
 * each part's visible surface that the sensor looked through — small for the scan's own ground-truth parts — and
 * for the first part moved sideways by three of its largest semi-axes, where the sensor saw what lies behind.
 */
#include <pcl/superquadric/recognition/free_space_check.h>
#include <pcl/superquadric/io/superquadric_io.h>
#include <pcl/superquadric/common/surface_sampling.h>

#include <pcl/io/pcd_io.h>

#include <cstdio>
#include <iostream>

int
main (int argc, char **argv)
{
  namespace sq = pcl::superquadric;
  if (argc != 3)
  {
    std::cerr << "usage: " << argv[0] << " scan.pcd parts.pcd\n";
    return 1;
  }
  pcl::PointCloud<pcl::PointXYZ> scan;
  std::vector<sq::SuperquadricPart> parts;
  std::string error;
  if (pcl::io::loadPCDFile (argv[1], scan) < 0 || !sq::loadSuperquadricPCD (argv[2], parts, error) || parts.empty ())
  {
    std::cerr << "cannot read the inputs " << error << "\n";
    return 1;
  }
  sq::FreeSpaceCheck check;
  if (!check.setObservation (scan, error))
  {
    std::cerr << error << "\n";
    return 1;
  }
  std::printf ("angular point spacing %.3g rad\n", check.getAngularSpacing ());
  auto report = [&check] (const char *what, const sq::Superquadric &model) {
    const auto samples = sq::sampleSurfaceUniform (model, 400, 1);
    const sq::FreeSpaceCounts c = check.evaluate (samples, 0.5 * model.getSize ().minCoeff ());
    std::printf ("%s: %.2f of %zu observed samples in free space (%zu explained, %zu hidden, %zu without data)\n",
                 what, c.violatingFraction (), c.observed (), c.explained, c.occluded, c.no_data);
  };
  for (std::size_t i = 0; i < parts.size () && i < 5; ++i)
    report (("part " + std::to_string (parts[i].label)).c_str (), parts[i].model);
  sq::Superquadric moved = parts[0].model;
  moved.setTranslation (moved.getTranslation () + moved.getRotation ().col (0) * 3.0 * moved.getSize ().maxCoeff ());
  report ("part 1 moved", moved);
  return 0;
}
