/*
 * Example: a one-part object model from a single object's cloud, and recognising it.
 *   make_single_part_model cloud.pcd
 * Shows: fitting the cloud (outlier-robust), makeSinglePartModel () with its margins (the constraint intervals
 * V, V', S, H around the fit, P = 1, E from the fit's RMS distance), the model as JSON, and recognising the
 * model in a scene made of the fitted superquadric itself, moved to another pose.
 */
#include <pcl/superquadric/common/cloud_conversion.h>
#include <pcl/superquadric/recognition/interpretation_tree_recognition.h>
#include <pcl/superquadric/recognition/object_model_from_fit.h>
#include <pcl/superquadric/fitting/superquadric_fitting.h>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <iostream>

int
main (int argc, char **argv)
{
  namespace sq = pcl::superquadric;
  if (argc != 2)
  {
    std::cerr << "usage: " << argv[0] << " cloud.pcd\n";
    return 1;
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  if (pcl::io::loadPCDFile (argv[1], cloud) != 0)
  {
    std::cerr << "cannot read " << argv[1] << "\n";
    return 1;
  }
  sq::FitOptions fit_options;
  fit_options.robust = true;
  const sq::FitResult fit = sq::SuperquadricFitter (fit_options).fit (sq::toPointMatrix (cloud));
  if (!fit.success)
  {
    std::cerr << "fit failed: " << fit.message << "\n";
    return 1;
  }

  sq::SinglePartModelOptions options; // size margin 0.5 (relative), shape margin 0.5, E = 3 x RMS
  options.name = "example_object";
  options.units = "m";
  sq::ObjectModel model;
  std::string error;
  if (!sq::makeSinglePartModel (fit.model, fit.rms_distance, options, model, error))
  {
    std::cerr << "cannot make the model: " << error << "\n";
    return 1;
  }
  std::cout << "one-part model from " << fit.model.toString () << ":\n" << sq::toJson (model) << "\n";

  // The fitted part itself, turned and moved, is a scene the model must be recognised in.
  sq::SuperquadricPart part;
  part.model = fit.model;
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity ();
  moved.rotate (Eigen::AngleAxisd (0.7, Eigen::Vector3d (1.0, 2.0, 0.5).normalized ()));
  moved.translation () = Eigen::Vector3d (0.3, -0.1, 1.2);
  part.model.setPose (moved * fit.model.getPose ());
  part.label = 1;
  sq::InterpretationTreeRecognition recognition;
  recognition.setObjectModels ({model});
  recognition.setSceneParts ({part});
  std::vector<sq::RecognitionHypothesis> detections;
  if (!recognition.recognize (detections))
    return 1;
  std::cout << detections.size () << " detection(s)";
  if (!detections.empty ())
    std::cout << ", centre " << detections[0].parts[0].getTranslation ().transpose ();
  std::cout << "\n";
  return detections.size () == 1 ? 0 : 1;
}
