/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/common/superquadric_part.h>
#include <pcl/superquadric/common/input_limits.h>

#include <cmath>

namespace pcl
{
namespace superquadric
{
PointSuperquadric
toPoint (const SuperquadricPart &part)
{
  PointSuperquadric p;
  const Superquadric &m = part.model;
  const Eigen::Vector3d angles = m.getEulerZYZ ();
  p.x = static_cast<float> (m.getTranslation ().x ());
  p.y = static_cast<float> (m.getTranslation ().y ());
  p.z = static_cast<float> (m.getTranslation ().z ());
  p.data[3] = 1.0f;
  p.a1 = static_cast<float> (m.getSize ()[0]);
  p.a2 = static_cast<float> (m.getSize ()[1]);
  p.a3 = static_cast<float> (m.getSize ()[2]);
  p.e1 = static_cast<float> (m.getEpsilon1 ());
  p.e2 = static_cast<float> (m.getEpsilon2 ());
  p.phi = static_cast<float> (angles[0]);
  p.theta = static_cast<float> (angles[1]);
  p.psi = static_cast<float> (angles[2]);
  p.label = part.label;
  p.support = part.support;
  p.fit_error = part.fit_error;
  p.model_type = static_cast<std::uint32_t> (part.type);
  return p;
}

bool
fromPoint (const PointSuperquadric &p, SuperquadricPart &part, std::string *why)
{
  const float values[] = {p.x, p.y, p.z, p.a1, p.a2, p.a3, p.e1, p.e2, p.phi, p.theta, p.psi, p.fit_error};
  for (float v : values)
    if (!isPlausibleInput (v))
    {
      if (why)
        *why = std::isfinite (v) ? "value beyond +-1e15" : "non-finite value";
      return false;
    }
  if (p.model_type > static_cast<std::uint32_t> (PartModelType::PLANE))
  {
    if (why)
      *why = "unknown model_type " + std::to_string (p.model_type);
    return false;
  }
  part.type = static_cast<PartModelType> (p.model_type);
  if (part.type == PartModelType::SUPERQUADRIC)
  {
    if (!(p.a1 > 0.0f && p.a2 > 0.0f && p.a3 > 0.0f))
    {
      if (why)
        *why = "non-positive size a1, a2 or a3";
      return false;
    }
    if (!(p.e1 > 0.0f && p.e2 > 0.0f) || p.e1 > 10.0f || p.e2 > 10.0f)
    {
      if (why)
        *why = "shape e1, e2 out of range (0, 10]";
      return false;
    }
  }
  else if (!(p.a1 >= 0.0f && p.a2 >= 0.0f))
  {
    if (why)
      *why = "negative plane extent";
    return false;
  }
  part.model = Superquadric (Eigen::Vector3d (p.a1, p.a2, p.a3), p.e1, p.e2, Eigen::Vector3d (p.x, p.y, p.z),
                             rotationFromEulerZYZ (p.phi, p.theta, p.psi));
  part.label = p.label;
  part.support = p.support;
  part.fit_error = p.fit_error;
  return true;
}

pcl::PointCloud<PointSuperquadric>
toCloud (const std::vector<SuperquadricPart> &parts)
{
  pcl::PointCloud<PointSuperquadric> cloud;
  cloud.reserve (parts.size ());
  for (const SuperquadricPart &part : parts)
    cloud.push_back (toPoint (part));
  cloud.width = static_cast<std::uint32_t> (parts.size ());
  cloud.height = 1;
  cloud.is_dense = true;
  return cloud;
}

} // namespace superquadric
} // namespace pcl
