/*
 * Example: unseen wildcards (VerificationOptions::max_unseen_free_space_fraction).
 *   unseen_wildcards data/models/figurine.json data/scans/complex_scene02.gt.pcd data/scans/complex_scene02.pcd
 * Shows: a wildcard hanging from a matched part is hidden or missing from the view, so somewhere it could hang
 * must be out of sight. The example recognises the model among a scan's parts (with the scan for verification),
 * takes the first detection that matches the head, makes its head a wildcard, and verifies that interpretation
 * against the scan as it is (the head is there, only unmatched), with the head's pixels moved 40 mm towards the
 * sensor (something in front of the head) and with them moved 200 mm away (the sensor saw past the place of the
 * head), with the check on (the default) and off. The matched parts' own free-space checks are off here: pixels
 * moved away from the neck would also open the torso's top to the sensor, which a real scan of a headless torso
 * would show as the torso's surface.
 */
#include <pcl/superquadric/recognition/free_space_check.h>
#include <pcl/superquadric/recognition/interpretation_tree_recognition.h>
#include <pcl/superquadric/recognition/interpretation_verification.h>
#include <pcl/superquadric/common/object_model.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace sq = pcl::superquadric;

namespace
{
/** Free-space reasoning over an organized scan and its sensor origin. */
std::shared_ptr<sq::FreeSpaceCheck>
observe (const pcl::PointCloud<pcl::PointXYZL> &scan)
{
  auto check = std::make_shared<sq::FreeSpaceCheck> ();
  std::string error;
  if (!check->setObservation (scan, error))
    std::cerr << error << "\n";
  return check;
}
} // namespace

int
main (int argc, char **argv)
{
  if (argc != 4)
  {
    std::cerr << "usage: " << argv[0] << " model.json gt_parts.pcd labelled_scan.pcd\n";
    return 1;
  }
  sq::ObjectModel model;
  std::vector<sq::SuperquadricPart> parts;
  pcl::PointCloud<pcl::PointXYZL> scan;
  std::string error;
  if (!sq::loadObjectModel (argv[1], model, error) || !sq::loadSuperquadricPCD (argv[2], parts, error) ||
      pcl::io::loadPCDFile (argv[3], scan) < 0 || !scan.isOrganized ())
  {
    std::cerr << "cannot read the inputs (the scan must be organized): " << error << "\n";
    return 1;
  }
  // Each scene part's region (its labelled range points).
  std::map<std::uint32_t, std::size_t> index;
  for (std::size_t i = 0; i < parts.size (); ++i)
    index[parts[i].label] = i;
  std::vector<std::vector<Eigen::Vector3d>> gathered (parts.size ());
  for (const auto &p : scan)
    if (std::isfinite (p.z) && index.count (p.label))
      gathered[index[p.label]].emplace_back (p.x, p.y, p.z);
  std::vector<Eigen::Matrix3Xd> regions (parts.size ());
  for (std::size_t i = 0; i < parts.size (); ++i)
  {
    regions[i].resize (3, static_cast<Eigen::Index> (gathered[i].size ()));
    for (std::size_t c = 0; c < gathered[i].size (); ++c)
      regions[i].col (static_cast<Eigen::Index> (c)) = gathered[i][c];
  }
  // Recognition first: the first detection with its head matched, as an assignment of scene parts to model parts.
  sq::InterpretationTreeRecognition recognition;
  recognition.setObjectModels ({model});
  recognition.setSceneParts (parts);
  recognition.setInputCloud (std::make_shared<pcl::PointCloud<pcl::PointXYZL>> (scan));
  std::vector<sq::RecognitionHypothesis> detections;
  if (!recognition.recognize (detections))
    return 1;
  const int head = model.partIndex ("head");
  std::vector<int> found;
  for (const auto &d : detections)
    if (head >= 0 && d.matches[static_cast<std::size_t> (head)].scene_label && found.empty ())
      for (const auto &m : d.matches)
        found.push_back (m.scene_label ? static_cast<int> (index[*m.scene_label]) : -1);
  if (found.empty ())
    {
      std::cerr << "no detection matches the head\n";
      return 1;
    }
  const std::uint32_t head_label = parts[static_cast<std::size_t> (found[head])].label;
  std::vector<int> headless = found;
  headless[head] = -1;

  // The head's pixels moved along their rays: towards the sensor (hidden behind something) or away (seen past).
  const Eigen::Vector3f origin = scan.sensor_origin_.head<3> ();
  const auto moved = [&] (float along) {
    pcl::PointCloud<pcl::PointXYZL> out = scan;
    for (auto &p : out)
      if (p.label == head_label && std::isfinite (p.z))
        p.getVector3fMap () += along * (p.getVector3fMap () - origin).normalized ();
    return out;
  };
  sq::InterpretationVerifier verifier;
  verifier.setModel (model);
  verifier.setSceneParts (parts);
  verifier.setRegions (regions);
  sq::VerificationOptions on, off;
  on.max_free_space_fraction = on.max_object_free_space_fraction = 1.0; // only the unseen-part check judges
  off = on;
  off.max_unseen_free_space_fraction = 1.0;
  const auto judge = [&] (const char *what, const pcl::PointCloud<pcl::PointXYZL> &cloud) {
    verifier.setFreeSpaceCheck (observe (cloud));
    std::cout << what << ":";
    for (const auto *options : {&on, &off})
    {
      verifier.setOptions (*options);
      const sq::VerificationResult r = verifier.verify (headless);
      std::cout << (options == &on ? " on: " : ", off: ") << sq::toString (r.stage);
      if (!r.accepted ())
        std::cout << " (" << r.reason << ")";
    }
    std::cout << "\n";
  };
  verifier.setFreeSpaceCheck (observe (scan));
  const sq::VerificationResult correct = verifier.verify (found);
  std::cout << "the detection, verified again: " << sq::toString (correct.stage)
            << (correct.accepted () ? "" : " (" + correct.reason + ")") << "\n";
  std::cout << "the head a wildcard, its part left unmatched\n";
  judge ("the head as scanned", scan);
  judge ("something in front of the head", moved (-40.0f));
  judge ("the sensor saw past the head", moved (200.0f));
  return 0;
}
