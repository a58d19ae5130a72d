/*
 * Example: the silhouette prior and the free-space term of a segmented part's final fit, on realistic figurines.
 *   silhouette_prior data/scenes/figurines_realistic.json
 * Shows: a simulated scan of two figurines, an H object and a box on a table (parts tapered, bent and bumped),
 * segmented with the superquadric family's silhouette prior and free-space term off (the default) and on
 * (SuperquadricFamily::setSilhouettePriorWeight (1), setFreeSpaceWeight (1)). The segments are the same; each
 * part's final fit differs. Seen from one side, a part's points are also explained by a far larger solid whose flank
 * passes through them; the silhouette prior keeps the solid within its region's outline where the part visibly ends,
 * and the free-space term out of the space the sensor saw through beside it. Printed per true part covered by one
 * segment: its superquadric's volume over the true volume, without and with them.
 */
#include <pcl/superquadric/segmentation/part_model_families.h>
#include <pcl/superquadric/simulation/range_scanner.h>
#include <pcl/superquadric/simulation/scene_description.h>
#include <pcl/superquadric/segmentation/superquadric_segmentation.h>

#include <pcl/common/io.h>
#include <pcl/common/point_tests.h>

#include <cstdio>
#include <iostream>
#include <map>

namespace sq = pcl::superquadric;

int
main (int argc, char **argv)
{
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

  std::vector<sq::SuperquadricPart> parts[2];
  std::vector<std::uint32_t> labels;
  for (int with_view = 0; with_view < 2; ++with_view)
  {
    auto superquadrics = std::make_shared<sq::SuperquadricFamily> ();
    superquadrics->setSilhouettePriorWeight (with_view ? 1.0 : 0.0);
    superquadrics->setFreeSpaceWeight (with_view ? 1.0 : 0.0);
    sq::SuperquadricSegmentation<pcl::PointXYZ> segmentation;
    segmentation.setFamilies ({std::make_shared<sq::PlaneFamily> (), superquadrics});
    segmentation.setInputCloud (cloud);
    std::vector<pcl::PointIndices> clusters;
    if (!segmentation.segment (clusters, parts[with_view]))
      return 1;
    labels = segmentation.getLabels (); // the same segments both times
  }

  // Each true part whose pixels are mostly (80%) one segment that is mostly (80%) that part.
  std::map<std::uint32_t, std::map<std::uint32_t, std::size_t>> overlap; // true label -> segment -> pixels
  std::map<std::uint32_t, std::size_t> true_size, segment_size;
  for (std::size_t i = 0; i < scan.cloud.size (); ++i)
    if (pcl::isFinite (scan.cloud[i]))
    {
      ++true_size[scan.cloud[i].label];
      ++segment_size[labels[i]];
      if (labels[i] != 0)
        ++overlap[scan.cloud[i].label][labels[i]];
    }
  std::size_t compared = 0, oversized[2] = {0, 0};
  for (const sq::SuperquadricPart &truth : scan.parts)
  {
    if (truth.type != sq::PartModelType::SUPERQUADRIC || !overlap.count (truth.label))
      continue;
    for (const auto &[segment, n] : overlap[truth.label])
    {
      if (n < 0.8 * true_size[truth.label] || n < 0.8 * segment_size[segment])
        continue;
      double ratio[2] = {0.0, 0.0};
      for (int p = 0; p < 2; ++p)
        for (const sq::SuperquadricPart &part : parts[p])
          if (part.label == segment && part.type == sq::PartModelType::SUPERQUADRIC)
            ratio[p] = part.model.volume () / truth.model.volume ();
      if (!(ratio[0] > 0.0) || !(ratio[1] > 0.0))
        continue;
      std::printf ("  part %6u: volume / true %.2f without, %.2f with\n", truth.label, ratio[0], ratio[1]);
      ++compared;
      for (int p = 0; p < 2; ++p)
        oversized[p] += ratio[p] > 2.0;
    }
  }
  std::printf ("of %zu parts, more than 2 times the true volume: %zu without the silhouette prior and free-space "
               "term, %zu with them (%s)\n",
               compared, oversized[0], oversized[1], oversized[1] < oversized[0] ? "fewer with them" : "not fewer");
  return 0;
}
