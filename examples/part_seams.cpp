/*
 * Example: where the labelled parts of a range image touch, and how the surface folds across each boundary.
 *   part_seams data/scans/isolated_walking_view1.pcd
 * Shows: findPartSeams on an organized labelled scan (here the simulator's ground-truth part labels): per pair of
 * touching labels the contacts and the fold, positive over a convex edge of one solid, negative where two solids
 * meet (a limb on the torso), about 0 across a smooth surface. groupAdjacentParts never groups parts whose fold is
 * below -PartGroupingOptions::max_concave_fold_deg (two solids) or above max_convex_fold_deg (a ridge: two faces of
 * a box).
 */
#include <pcl/superquadric/segmentation/part_seam.h>
#include <pcl/superquadric/recognition/scene_part_grouping.h>

#include <pcl/io/pcd_io.h>

#include <iostream>
#include <vector>

namespace sq = pcl::superquadric;

int
main (int argc, char **argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: " << argv[0] << " labelled_scan.pcd\n";
    return 1;
  }
  pcl::PointCloud<pcl::PointXYZL> scan;
  if (pcl::io::loadPCDFile (argv[1], scan) < 0)
  {
    std::cerr << "cannot read " << argv[1] << "\n";
    return 1;
  }
  // Two image neighbours touch when at most 4 median point spacings apart (the grouping's default).
  const double spacing = sq::medianNeighbourSpacing (scan);
  if (!(spacing > 0.0))
  {
    std::cerr << "no labelled neighbours in " << argv[1] << "\n";
    return 1;
  }
  const double gap = sq::PartGroupingOptions ().max_gap_factor * spacing;

  std::vector<sq::PartSeam> seams;
  std::string error;
  if (!sq::findPartSeams (scan, gap, sq::PartGroupingOptions ().seam_band, seams, error))
  {
    std::cerr << error << "\n";
    return 1;
  }
  const double limit = sq::PartGroupingOptions ().max_concave_fold_deg;
  const double ridge = sq::PartGroupingOptions ().max_convex_fold_deg;
  int inward = 0, outward = 0;
  for (const sq::PartSeam &s : seams)
  {
    std::cout << "seam " << s.label_a << "-" << s.label_b << ": " << s.contacts << " contacts (" << s.measured
              << " measured), fold " << s.fold_deg << " deg\n";
    inward += s.fold_deg < -limit;
    outward += s.fold_deg > ridge;
  }
  std::cout << seams.size () << " seams, " << inward << " fold inward by more than " << limit
            << " degrees (two solids meeting), " << outward << " outward by more than " << ridge
            << " (a ridge): never grouped\n";
  return 0;
}
