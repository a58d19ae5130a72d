/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/common/euler_zyz.h>
#include <pcl/superquadric/common/object_model.h>

#include <map>
#include <vector>

namespace pcl
{
namespace superquadric
{
std::vector<Superquadric>
forwardKinematics (const ObjectModel &model, const Eigen::Isometry3d &object_pose, const JointAngles &angles)
{
  const std::size_t n = model.parts.size ();
  std::vector<Superquadric> world (n);
  std::vector<bool> placed (n, false);
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < n; ++i)
  {
    const ModelPart &p = model.parts[i];
    // Size and shape from the model; the pose defaults to the object pose (only parts not connected to the
    // central part, i.e. of an invalid model, keep it).
    world[i] = Superquadric (p.size, p.e1, p.e2, object_pose.translation (), object_pose.linear ());
    index.emplace (p.name, static_cast<int> (i));
  }
  const auto central = index.find (model.central_part);
  if (central == index.end ())
    return world;
  placed[central->second] = true;

  // Walk the joint tree from the central part (depth first, explicit stack).
  std::vector<int> stack {central->second};
  while (!stack.empty ())
  {
    const int i = stack.back ();
    stack.pop_back ();
    const Eigen::Matrix3d r_i = world[i].getRotation ();
    const Eigen::Vector3d c_i = world[i].getTranslation ();
    for (const Joint &joint : model.joints)
    {
      if (joint.parent != model.parts[i].name)
        continue;
      const auto child = index.find (joint.child);
      if (child == index.end () || placed[child->second])
        continue; // unknown part or a cycle: leave it
      Eigen::Vector3d zyz = Eigen::Vector3d::Zero ();
      if (joint.type == JointType::RIGID)
        zyz = joint.rotation_zyz;
      else
      {
        const auto a = angles.find (joint.child);
        if (a != angles.end ())
          zyz = a->second;
      }
      const Eigen::Matrix3d r_j = r_i * rotationFromEulerZYZ (zyz);
      const Eigen::Vector3d c_j = c_i + r_i * joint.parent_offset - r_j * joint.child_offset;
      world[child->second].setRotation (r_j);
      world[child->second].setTranslation (c_j);
      placed[child->second] = true;
      stack.push_back (child->second);
    }
  }
  return world;
}

} // namespace superquadric
} // namespace pcl
