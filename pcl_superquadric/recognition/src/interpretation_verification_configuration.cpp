/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * InterpretationVerifier::configure (): the model parts placed from the matched scene parts (Eq. 3), joint by joint.
 */
#include <pcl/superquadric/recognition/interpretation_verification.h>
#include <pcl/superquadric/common/euler_zyz.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace pcl
{
namespace superquadric
{
namespace
{
/** Rotation taking the unit local axis \a k to the unit direction \a s: for the z axis the paper's Eq. 3
  * (phi = atan2 (s_y, s_x), theta = atan2 (sqrt (s_x^2 + s_y^2), s_z), psi = 0); for x and y the minimal
  * rotation (identity when s is the axis itself). */
Eigen::Matrix3d
alignAxis (int k, const Eigen::Vector3d &s)
{
  if (k == 2)
  {
    const double rxy = std::hypot (s.x (), s.y ());
    const double phi = rxy > 1e-12 ? std::atan2 (s.y (), s.x ()) : 0.0;
    return rotationFromEulerZYZ (phi, std::atan2 (rxy, s.z ()), 0.0);
  }
  return Eigen::Quaterniond::FromTwoVectors (Eigen::Vector3d::Unit (k), s).toRotationMatrix ();
}
} // namespace

Eigen::Matrix3d
InterpretationVerifier::alignedRotation (int part, int scene_index) const
{
  return scene_[scene_index].model.getRotation () *
         Eigen::Quaterniond::FromTwoVectors (Eigen::Vector3d::Unit (main_axis_[part]),
                                             Eigen::Vector3d::Unit (scene_axis_index_[scene_index]))
             .toRotationMatrix ();
}

std::vector<Superquadric>
InterpretationVerifier::configure (const std::vector<int> &assignment) const
{
  const std::size_t n = model_.parts.size ();
  std::vector<Superquadric> world (n);
  for (std::size_t i = 0; i < n; ++i)
    world[i] = Superquadric (model_.parts[i].size, model_.parts[i].e1, model_.parts[i].e2);
  if (central_ < 0 || assignment.size () != n || assignment[central_] < 0)
    return world;

  // --- The central part: its centre is the matched scene part's; its main axis goes along one of the scene
  // part's axes (the scene part's main axis when nothing else is known) and the roll about it is solved in
  // closed form so that the joints of the matched children come out nearest to where the scene says.
  const Superquadric &central_scene = scene_[assignment[central_]].model;
  const Eigen::Vector3d c0 = central_scene.getTranslation ();
  const int kc = main_axis_[central_];
  std::vector<Eigen::Vector3d> v, w; // R v ~ w for each matched child
  for (const int k : child_joints_[central_])
  {
    const Joint &joint = model_.joints[k];
    const int j = joint_child_[k];
    if (assignment[j] < 0)
      continue;
    const Eigen::Vector3d child_centre = scene_[assignment[j]].model.getTranslation ();
    const Eigen::Vector3d t = child_centre - c0;
    if (joint.type == JointType::RIGID)
    {
      v.push_back (joint.parent_offset - rotationFromEulerZYZ (joint.rotation_zyz) * joint.child_offset);
      w.push_back (t);
    }
    else
    {
      // R_j r_ji ~ (r_ji . e_k) * (+-u_j): the joint lies along the child's main axis, at the end nearer the
      // parent.
      const Eigen::Vector3d uj = scene_axis_[assignment[j]];
      const double along = joint.child_offset[main_axis_[j]];
      const Eigen::Vector3d plus = child_centre + along * uj;
      const Eigen::Vector3d minus = child_centre - along * uj;
      const double sigma = (plus - c0).norm () <= (minus - c0).norm () ? 1.0 : -1.0;
      v.push_back (joint.parent_offset);
      w.push_back (t + sigma * along * uj);
    }
  }
  Eigen::Matrix3d best_rotation = alignedRotation (central_, assignment[central_]);
  if (!v.empty ())
  {
    double best_residual = std::numeric_limits<double>::infinity ();
    for (int m = 0; m < 3; ++m)
      for (const double sign : {1.0, -1.0})
      {
        Eigen::Matrix3d q;
        if (m == kc && sign > 0.0)
          q.setIdentity ();
        else if (m == kc)
          q = Eigen::AngleAxisd (M_PI, Eigen::Vector3d::Unit ((kc + 1) % 3)).toRotationMatrix ();
        else
          q = Eigen::Quaterniond::FromTwoVectors (Eigen::Vector3d::Unit (kc), sign * Eigen::Vector3d::Unit (m))
                  .toRotationMatrix ();
        const Eigen::Matrix3d r0 = central_scene.getRotation () * q;
        const Eigen::Vector3d u = r0.col (kc);
        double a = 0.0, b = 0.0;
        for (std::size_t i = 0; i < v.size (); ++i)
        {
          const Eigen::Vector3d qv = r0 * v[i];
          const Eigen::Vector3d perp = qv - u * u.dot (qv);
          a += w[i].dot (perp);
          b += w[i].dot (u.cross (qv));
        }
        const double alpha = (std::abs (a) + std::abs (b) > 1e-12) ? std::atan2 (b, a) : 0.0;
        const Eigen::Matrix3d r = Eigen::AngleAxisd (alpha, u).toRotationMatrix () * r0;
        double residual = 0.0;
        for (std::size_t i = 0; i < v.size (); ++i)
          residual += (r * v[i] - w[i]).squaredNorm ();
        if (residual < best_residual - 1e-9)
        {
          best_residual = residual;
          best_rotation = r;
        }
      }
  }
  world[central_].setRotation (best_rotation);
  world[central_].setTranslation (c0);

  // --- Joint by joint outwards (breadth first from the central part).
  std::vector<int> queue {central_};
  for (std::size_t head = 0; head < queue.size (); ++head)
  {
    const int i = queue[head];
    const Eigen::Matrix3d r_i = world[i].getRotation ();
    const Eigen::Vector3d c_i = world[i].getTranslation ();
    for (const int k : child_joints_[i])
    {
      const Joint &joint = model_.joints[k];
      const int j = joint_child_[k];
      const Eigen::Vector3d p = c_i + r_i * joint.parent_offset;
      Eigen::Matrix3d r_j = r_i;
      if (joint.type == JointType::RIGID)
        r_j = r_i * rotationFromEulerZYZ (joint.rotation_zyz);
      else
      {
        // Direction of the part's main axis: the matched scene part's main axis (Eq. 3), or, for a wildcard
        // with a matched child, the direction from the joint towards that child; else the neutral pose.
        Eigen::Vector3d axis = Eigen::Vector3d::Zero ();
        Eigen::Vector3d target = Eigen::Vector3d::Zero ();
        const Joint *grandchild_joint = nullptr;
        if (assignment[j] >= 0)
        {
          axis = scene_axis_[assignment[j]];
          target = scene_[assignment[j]].model.getTranslation ();
        }
        else if (const int g = firstMatchedChildJoint (j, assignment); g >= 0)
        {
          const int gi = joint_child_[g];
          target = scene_[assignment[gi]].model.getTranslation ();
          if ((target - p).norm () > 1e-9)
          {
            axis = (target - p).normalized ();
            grandchild_joint = &model_.joints[g];
          }
        }
        if (axis.squaredNorm () > 0.0)
        {
          double best = std::numeric_limits<double>::infinity ();
          for (const double sigma : {1.0, -1.0})
          {
            const Eigen::Matrix3d candidate = r_i * alignAxis (main_axis_[j], r_i.transpose () * (sigma * axis));
            const Eigen::Vector3d c_j = p - candidate * joint.child_offset;
            const Eigen::Vector3d reached =
                grandchild_joint ? Eigen::Vector3d (c_j + candidate * grandchild_joint->parent_offset) : c_j;
            const double miss = (reached - target).norm ();
            if (miss < best - 1e-12)
            {
              best = miss;
              r_j = candidate;
            }
          }
        }
      }
      world[j].setRotation (r_j);
      world[j].setTranslation (p - r_j * joint.child_offset);
      queue.push_back (j);
    }
  }
  return world;
}

int
InterpretationVerifier::firstMatchedChildJoint (int part, const std::vector<int> &assignment) const
{
  for (const int k : child_joints_[static_cast<std::size_t> (part)])
    if (assignment[static_cast<std::size_t> (joint_child_[k])] >= 0)
      return k;
  return -1;
}

Eigen::Vector3d
InterpretationVerifier::jointPoint (int joint, const std::vector<Superquadric> &configured) const
{
  const Superquadric &frame = configured[static_cast<std::size_t> (joint_parent_[static_cast<std::size_t> (joint)])];
  return frame.getRotation () * model_.joints[static_cast<std::size_t> (joint)].parent_offset + frame.getTranslation ();
}

} // namespace superquadric
} // namespace pcl
