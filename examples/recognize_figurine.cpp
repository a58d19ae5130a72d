/*
 * Example: recognise the figurine in a scene of superquadric parts.
 *   recognize_figurine data/models/figurine.json data/scans/complex_scene02.gt.pcd [data/scans/complex_scene02.pcd]
 * Shows: InterpretationTreeRecognition with one model, the scene parts from a superquadric PCD, the optional
 * labelled range image for the verification refit, and the accepted hypotheses (matches, score, pose).
 */
#include <pcl/superquadric/interpretation_tree_recognition.h>
#include <pcl/superquadric/superquadric_io.h>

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
  std::vector<sq::RecognitionHypothesis> detections;
  if (!recognition.recognize (detections))
    return 1;
  std::cout << detections.size () << " detection(s) among " << parts.size () << " scene parts\n";
  for (const auto &h : detections)
  {
    std::cout << h.model_name << ": score " << h.score << ", " << h.real_matches << " real matches, torso at "
              << h.pose.block<3, 1> (0, 3).transpose () << "\n";
    for (const auto &m : h.matches)
      std::cout << "  " << m.model_part << " -> "
                << (m.scene_label ? std::to_string (*m.scene_label) : std::string ("wildcard")) << "\n";
  }
  return 0;
}
