/*
 * Example: load a part-level object model and pose it with forward kinematics.
 *   object_model_kinematics data/models/figurine.json
 * Shows: loadObjectModel () with its error message, the joint tree, and forwardKinematics () for an object
 * pose plus flexible-joint angles (ZYZ, radians).
 */
#include <pcl/superquadric/common/object_model.h>

#include <iostream>

int
main (int argc, char **argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: " << argv[0] << " model.json\n";
    return 1;
  }
  pcl::superquadric::ObjectModel model;
  std::string error;
  if (!pcl::superquadric::loadObjectModel (argv[1], model, error))
  {
    std::cerr << "cannot load model: " << error << "\n";
    return 1;
  }
  std::cout << model.name << ": " << model.parts.size () << " parts, " << model.joints.size ()
            << " joints, central part " << model.central_part << " (" << model.units << ")\n";

  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity ();
  pose.translation () = Eigen::Vector3d (0.0, 0.0, 77.0);
  pcl::superquadric::JointAngles angles;
  if (model.partIndex ("upper_arm_1") >= 0)
    angles["upper_arm_1"] = Eigen::Vector3d (M_PI, 70.0 * M_PI / 180.0, 0.0); // raise the right arm sideways
  const auto parts = pcl::superquadric::forwardKinematics (model, pose, angles);
  for (std::size_t i = 0; i < parts.size (); ++i)
    std::cout << "  " << model.parts[i].name << ": centre " << parts[i].getTranslation ().transpose ()
              << ", volume " << parts[i].volume () << "\n";
  return 0;
}
