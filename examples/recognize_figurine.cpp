/*
 * Example: recognise the figurine in a scene of superquadric parts.
 *   recognize_figurine data/models/figurine.json data/scans/complex_scene02.gt.pcd [data/scans/complex_scene02.pcd]
 * Shows: InterpretationTreeRecognition with one model, the scene parts from a superquadric PCD, the optional
 * labelled range image for the verification refit and the free-space checks (each part, and the whole object), an
 * opt-in score threshold, and the accepted hypotheses (matches, score, pose, the object's free-space fraction).
 */
#include <pcl/superquadric/recognition/interpretation_tree_recognition.h>
#include <pcl/superquadric/io/superquadric_io.h>

#include <pcl/io/pcd_io.h>

#include <iostream>

int
main (int argc, char **argv)
{
  namespace sq = pcl::superquadric;
  if (argc < 3 || argc > 4)
  {
    std::cerr << "usage: " << argv[0] << " model.json scene_parts.pcd [labelled_scan.pcd]\n";
    return 1;
  }
  sq::ObjectModel model;
  std::vector<sq::SuperquadricPart> parts;
  std::string error;
  if (!sq::loadObjectModel (argv[1], model, error) || !sq::loadSuperquadricPCD (argv[2], parts, error))
  {
    std::cerr << error << "\n";
    return 1;
  }
  sq::InterpretationTreeRecognition recognition;
  recognition.setObjectModels ({model});
  recognition.setSceneParts (parts);
  if (argc == 4)
  {
    pcl::PointCloud<pcl::PointXYZL>::Ptr scan (new pcl::PointCloud<pcl::PointXYZL>);
    if (pcl::io::loadPCDFile (argv[3], *scan) < 0)
      return 1;
    recognition.setInputCloud (scan); // the refit uses each matched part's labelled points
  }
  // Defaults: with an organized scan and its VIEWPOINT, a part fails with more than 30% of its visible surface where
  // the sensor saw through it, an interpretation with more than 10% of all its parts' (max_object_free_space_fraction).
  sq::VerificationOptions verification;
  verification.score_margin = 0.5; // overrides the model's (figurine_segmented.json has 0.5, figurine.json none): an
                                   // interpretation of only P parts must fit within half its limits
  recognition.setVerificationOptions (verification);
  std::vector<sq::RecognitionHypothesis> detections;
  if (!recognition.recognize (detections))
    return 1;
  std::cout << detections.size () << " detection(s) among " << parts.size () << " scene parts\n";
  for (const auto &h : detections)
  {
    std::cout << h.model_name << ": score " << h.score << ", " << h.real_matches << " real matches, torso at "
              << h.pose.block<3, 1> (0, 3).transpose ();
    if (h.free_space >= 0.0) // judged against the scan's free space
      std::cout << ", " << h.free_space << " of its visible surface in free space";
    std::cout << "\n";
    for (const auto &m : h.matches)
      std::cout << "  " << m.model_part << " -> "
                << (m.scene_label ? std::to_string (*m.scene_label) : std::string ("wildcard")) << "\n";
  }
  return 0;
}
