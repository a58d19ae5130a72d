/*
 * Example: the support plane and a model's up axis (findSupportPlane, VerificationParameters::up_axis).
 *   support_plane data/models/figurine_segmented.json data/scans/isolated_walking_view1.pcd
 * Shows: a range image of a figurine on a table is segmented; the table is the scene's support plane (its largest
 * plane part, the normal turned to the side the other parts are on); the figurine model, whose up axis was learned
 * from segmented examples (pcl_sq_learn_model -up_axis 1), is recognised standing within its limit of the plane's
 * normal; with the support said to be turned over (setSupportNormal), the upright reading is refused at the
 * support stage, and what is left is the parts read upside down (the head taken for a thigh or a shank): the
 * kind of misread the check refuses when the support is the real one.
 */
#include <pcl/superquadric/recognition/interpretation_tree_recognition.h>
#include <pcl/superquadric/common/object_model.h>
#include <pcl/superquadric/segmentation/superquadric_segmentation.h>
#include <pcl/superquadric/recognition/support_plane.h>

#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace sq = pcl::superquadric;

int
main (int argc, char **argv)
{
  if (argc != 3)
  {
    std::cerr << "usage: " << argv[0] << " model_with_up_axis.json organized_scan.pcd\n";
    return 1;
  }
  sq::ObjectModel model;
  std::string error;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud (new pcl::PointCloud<pcl::PointXYZ>);
  if (!sq::loadObjectModel (argv[1], model, error) || pcl::io::loadPCDFile (argv[2], *cloud) < 0 ||
      !cloud->isOrganized ())
  {
    std::cerr << "cannot read the inputs (the scan must be organized): " << error << "\n";
    return 1;
  }
  if (!model.verification.up_axis)
  {
    std::cerr << "the model has no up axis (verification.up_axis)\n";
    return 1;
  }
  sq::SuperquadricSegmentation<pcl::PointXYZ> segmentation;
  segmentation.setInputCloud (cloud);
  std::vector<pcl::PointIndices> clusters;
  std::vector<sq::SuperquadricPart> parts;
  if (!segmentation.segment (clusters, parts))
    return 1;
  pcl::PointCloud<pcl::PointXYZL>::Ptr labelled (new pcl::PointCloud<pcl::PointXYZL>);
  pcl::copyPointCloud (*cloud, *labelled);
  for (std::size_t i = 0; i < labelled->size (); ++i)
    (*labelled)[i].label = segmentation.getLabels ()[i];

  sq::SupportPlane plane;
  if (!sq::findSupportPlane (parts, plane))
  {
    std::cerr << "no support plane among the " << parts.size () << " parts\n";
    return 1;
  }
  std::cout << "support plane: part " << plane.label << ", " << plane.support << " of " << cloud->size ()
            << " points, normal (" << plane.normal.transpose () << ")\n";

  sq::InterpretationTreeRecognition recognition;
  recognition.setObjectModels ({model});
  recognition.setSceneParts (parts);
  recognition.setInputCloud (labelled);
  recognition.setPartGrouping (true);
  int refused = 0;
  recognition.setTraceCallback ([&refused] (const sq::SearchTraceEntry &e) {
    refused += e.event == sq::SearchEvent::REJECTED && e.stage == sq::VerificationStage::SUPPORT;
  });
  std::vector<sq::RecognitionHypothesis> detections;
  if (!recognition.recognize (detections))
    return 1;
  const double limit = model.verification.max_up_angle * 180.0 / M_PI;
  std::cout << "standing on it: " << detections.size () << " detection(s)";
  if (!detections.empty ())
    std::cout << ", up axis " << detections[0].up_angle * 180.0 / M_PI << " degrees from the normal (limit " << limit
              << ")";
  std::cout << ", " << refused << " interpretation(s) refused at the support stage\n";

  // The matches of the upright reading, to look for them again.
  const auto matchesOf = [] (const sq::RecognitionHypothesis &h) {
    std::string text;
    for (const auto &m : h.matches)
      text += m.model_part + "=" + (m.scene_label ? std::to_string (*m.scene_label) : std::string ("#")) + " ";
    return text;
  };
  const std::string upright = detections.empty () ? std::string () : matchesOf (detections[0]);
  refused = 0;
  recognition.setSupportNormal (-plane.normal);
  if (!recognition.recognize (detections))
    return 1;
  bool found_again = false;
  for (const auto &h : detections)
    found_again = found_again || matchesOf (h) == upright;
  std::cout << "support turned over: " << refused << " interpretation(s) refused at the support stage, the upright "
            << "reading " << (found_again ? "still accepted" : "refused") << "; " << detections.size ()
            << " detection(s)";
  if (!detections.empty ())
    std::cout << ", the best reads the figurine upside down: " << matchesOf (detections[0]);
  std::cout << "\n";
  return 0;
}
