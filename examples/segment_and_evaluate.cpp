/*
 * Example: segment a labelled range image into superquadrics and planes, and score the result against its
 * ground truth.
 *   segment_and_evaluate data/scans/isolated_walking_view1.pcd data/scans/isolated_walking_view1.gt.pcd
 * Shows: SuperquadricSegmentation on an organized cloud, the Hoover et al. metrics (evaluateSegmentation) on the
 * scan's own ground-truth labels, and how close each correctly detected part's superquadric comes to the true one
 * (comparePartShapes).
 */
#include <pcl/superquadric/io/superquadric_io.h>
#include <pcl/superquadric/segmentation/part_shape_evaluation.h>
#include <pcl/superquadric/segmentation/segmentation_evaluation.h>
#include <pcl/superquadric/segmentation/superquadric_segmentation.h>

#include <pcl/io/pcd_io.h>

#include <iostream>

int
main (int argc, char **argv)
{
  namespace sq = pcl::superquadric;
  if (argc != 3)
  {
    std::cerr << "usage: " << argv[0] << " labelled_scan.pcd ground_truth_parts.pcd\n";
    return 1;
  }
  pcl::PointCloud<pcl::PointXYZL>::Ptr scan (new pcl::PointCloud<pcl::PointXYZL>);
  std::vector<sq::SuperquadricPart> truth;
  std::string error;
  if (pcl::io::loadPCDFile (argv[1], *scan) < 0 || !sq::loadSuperquadricPCD (argv[2], truth, error))
  {
    std::cerr << "cannot read the inputs " << error << "\n";
    return 1;
  }
  sq::SuperquadricSegmentation<pcl::PointXYZL> segmentation;
  segmentation.setInputCloud (scan); // organized; the 'label' field is the ground truth, not used here
  std::vector<pcl::PointIndices> clusters;
  std::vector<sq::SuperquadricPart> parts;
  if (!segmentation.segment (clusters, parts))
    return 1;

  pcl::PointCloud<pcl::PointXYZL> machine = *scan;
  const std::vector<std::uint32_t> &labels = segmentation.getLabels ();
  for (std::size_t i = 0; i < machine.size (); ++i)
    machine[i].label = labels[i];
  sq::HooverResult result;
  if (!sq::evaluateSegmentation (*scan, machine, sq::HooverOptions (), result, error))
  {
    std::cerr << error << "\n";
    return 1;
  }
  std::cout << parts.size () << " parts; " << result.summary () << "\n";
  for (const sq::PartShapeComparison &c : sq::comparePartShapes (result, truth, parts))
    std::cout << "  part " << c.gt_label << " as " << c.machine_label << ": volume x " << c.volume_ratio
              << ", sorted semi-axes x " << c.size_ratio.transpose () << "\n";
  return 0;
}
