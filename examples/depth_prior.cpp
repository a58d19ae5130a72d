/*
 * Example: the depth prior of a segmented part's final fit, on a Kinect-range person.
 *   depth_prior data/scenes/person_kinect.json
 * Shows: a simulated 640 x 480 Kinect scan of a person 3.3 m away, segmented (1 cm threshold, quantised depth
 * smoothed) with the superquadric family's depth prior off (SuperquadricFamily::setDepthPriorWeight (0)) and on
 * (the default). The segments are the same; each part's final fit differs. A body part seen from the front shows
 * its facing side only, and by distance alone a much deeper solid explains it as well; the prior keeps the
 * solid about as deep as the points are wide. Printed per body part: its superquadric's half depth along the line
 * of sight (the part's largest segment), without and with the prior, against the truth.
 */
#include <pcl/superquadric/fitting/depth_prior.h>
#include <pcl/superquadric/segmentation/part_model_families.h>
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
namespace sq = pcl::superquadric;

/** Per ground-truth label, the segment label holding most of its points (0 when none does). */
std::map<std::uint32_t, std::uint32_t>
largestSegments (const pcl::PointCloud<pcl::PointXYZL> &truth, const std::vector<std::uint32_t> &labels)
{
  std::map<std::uint32_t, std::map<std::uint32_t, std::size_t>> counts;
  for (std::size_t i = 0; i < truth.size (); ++i)
    if (pcl::isFinite (truth[i]) && truth[i].label != 0 && labels[i] != 0)
      ++counts[truth[i].label][labels[i]];
  std::map<std::uint32_t, std::uint32_t> largest;
  for (const auto &[label, by_segment] : counts)
  {
    std::size_t best = 0;
    for (const auto &[segment, n] : by_segment)
      if (n > best)
      {
        best = n;
        largest[label] = segment;
      }
  }
  return largest;
}
} // namespace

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
  const Eigen::Vector3d sensor = cloud->sensor_origin_.head<3> ().cast<double> ();

  std::vector<sq::SuperquadricPart> parts[2];
  std::map<std::uint32_t, std::uint32_t> segment_of;
  for (int with_prior = 0; with_prior < 2; ++with_prior)
  {
    auto superquadrics = std::make_shared<sq::SuperquadricFamily> ();
    superquadrics->setDepthPriorWeight (with_prior ? sq::SuperquadricFamily::kDefaultDepthPriorWeight : 0.0);
    sq::SuperquadricSegmentation<pcl::PointXYZ> segmentation;
    segmentation.setFamilies ({std::make_shared<sq::PlaneFamily> (), superquadrics});
    segmentation.setInputCloud (cloud);
    segmentation.setDistanceThreshold (0.01); // metres
    segmentation.setSmoothingRadius (3);
    std::vector<pcl::PointIndices> clusters;
    if (!segmentation.segment (clusters, parts[with_prior]))
      return 1;
    segment_of = largestSegments (scan.cloud, segmentation.getLabels ()); // the same segments both times
  }

  const sq::ObjectGroundTruth &person = scan.objects.at (0);
  std::size_t deep[2] = {0, 0}, seen = 0;
  for (std::size_t k = 0; k < person.part_labels.size (); ++k)
  {
    const std::uint32_t label = person.part_labels[k];
    if (!segment_of.count (label))
      continue; // not seen
    const sq::SuperquadricPart *truth = nullptr;
    for (const sq::SuperquadricPart &part : scan.parts)
      if (part.label == label)
        truth = &part;
    const sq::SuperquadricPart *fitted[2] = {nullptr, nullptr};
    for (int p = 0; p < 2; ++p)
      for (const sq::SuperquadricPart &part : parts[p])
        if (part.label == segment_of[label] && part.type == sq::PartModelType::SUPERQUADRIC)
          fitted[p] = &part;
    if (!truth || !fitted[0] || !fitted[1])
      continue; // a plane, or no ground truth
    // The line of sight from the sensor to the true part's centre.
    const Eigen::Vector3d direction = (truth->model.getTranslation () - sensor).normalized ();
    auto halfDepth = [&direction] (const sq::Superquadric &model) {
      return (model.getRotation ().transpose () * direction).cwiseProduct (model.getSize ()).norm ();
    };
    const double true_depth = halfDepth (truth->model);
    const double d0 = halfDepth (fitted[0]->model), d1 = halfDepth (fitted[1]->model);
    std::printf ("  %-14s half depth %.3f m: %.3f without the prior, %.3f with it\n", person.part_names[k].c_str (),
                 true_depth, d0, d1);
    ++seen;
    deep[0] += d0 > 1.5 * true_depth;
    deep[1] += d1 > 1.5 * true_depth;
  }
  std::printf ("of %zu body parts, more than 1.5 times too deep: %zu without the depth prior, %zu with it (%s)\n", seen,
               deep[0], deep[1], deep[1] < deep[0] ? "fewer with the prior" : "not fewer with the prior");
  return 0;
}
