/*
 * Example: segmenting a Kinect-range person with and without the smoothing of quantised depth.
 *   smooth_quantised_depth data/scenes/person_kinect.json
 * Shows: a simulated 640 x 480 Kinect scan of a person 3.3 m away (depth steps of about 2.5 cm there), segmented by
 * SuperquadricSegmentation with the 1 cm threshold that keeps a person's parts apart, first as it is and then with
 * setSmoothingRadius (3): the terraces of the quantised depth split the body parts into many pieces; smoothed, most
 * parts come out whole. Printed per ground-truth part: the share of its points in its largest segment.
 */
#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/simulation/scene_description.h>
#include <pcl/superquadric/segmentation/superquadric_segmentation.h>

#include <pcl/common/io.h>
#include <pcl/common/point_tests.h>

#include <cstdio>
#include <iostream>
#include <map>

namespace
{
/** Per ground-truth label, the share of its points that its largest segment holds (0 = unassigned counts). */
std::map<std::uint32_t, double>
largestShares (const pcl::PointCloud<pcl::PointXYZL> &truth, const std::vector<std::uint32_t> &labels)
{
  std::map<std::uint32_t, std::map<std::uint32_t, std::size_t>> counts;
  for (std::size_t i = 0; i < truth.size (); ++i)
    if (pcl::isFinite (truth[i]) && truth[i].label != 0)
      ++counts[truth[i].label][labels[i]];
  std::map<std::uint32_t, double> shares;
  for (const auto &[label, by_segment] : counts)
  {
    std::size_t total = 0, largest = 0;
    for (const auto &[segment, n] : by_segment)
    {
      total += n;
      if (segment != 0)
        largest = std::max (largest, n);
    }
    shares[label] = static_cast<double> (largest) / static_cast<double> (total);
  }
  return shares;
}
} // namespace

int
main (int argc, char **argv)
{
  namespace sq = pcl::superquadric;
  if (argc != 2)
  {
    std::cerr << "usage: " << argv[0] << " scene.json\n";
    return 1;
  }
  sq::SceneDescription scene;
  sq::ScanResult scan;
  std::string error;
  if (!sq::loadSceneDescription (argv[1], scene, error) || !sq::renderScene (scene, scan, error))
  {
    std::cerr << "cannot simulate the scene: " << error << "\n";
    return 1;
  }
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  pcl::copyPointCloud (scan.cloud, *cloud);
  std::map<std::uint32_t, double> shares[2];
  for (int smooth = 0; smooth < 2; ++smooth)
  {
    sq::SuperquadricSegmentation<pcl::PointXYZ> segmentation;
    segmentation.setInputCloud (cloud);
    segmentation.setDistanceThreshold (0.01); // metres
    segmentation.setSmoothingRadius (smooth ? 3 : 0);
    std::vector<pcl::PointIndices> clusters;
    std::vector<sq::SuperquadricPart> parts;
    if (!segmentation.segment (clusters, parts))
      return 1;
    std::printf ("%s: %zu parts, depth step %.4f at the median depth, %zu points smoothed\n",
                 smooth ? "smoothed" : "as scanned", parts.size (), segmentation.getDepthStep (),
                 segmentation.getSmoothedPointCount ());
    shares[smooth] = largestShares (scan.cloud, segmentation.getLabels ());
  }
  std::size_t whole[2] = {0, 0};
  const sq::ObjectGroundTruth &person = scan.objects.at (0);
  for (std::size_t k = 0; k < person.part_labels.size (); ++k)
  {
    const std::uint32_t label = person.part_labels[k];
    if (!shares[0].count (label))
      continue; // not seen
    std::printf ("  %-12s largest segment: %.2f as scanned, %.2f smoothed\n", person.part_names[k].c_str (),
                 shares[0][label], shares[1][label]);
    for (int s = 0; s < 2; ++s)
      whole[s] += shares[s][label] >= 0.8;
  }
  std::printf ("parts with >= 80%% of their points in one segment: %zu as scanned, %zu smoothed (%s)\n", whole[0],
               whole[1], whole[1] > whole[0] ? "more whole parts smoothed" : "no more whole parts smoothed");
  return 0;
}
