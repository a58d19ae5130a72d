/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/superquadric_io.h>
#include <pcl/superquadric/input_limits.h>
#include <pcl/superquadric/atomic_file.h>
#include <pcl/superquadric/pcd_validation.h>

#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <sstream>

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

bool
loadSuperquadricPCD (const std::string &path, std::vector<SuperquadricPart> &parts, std::string &error)
{
  parts.clear ();
  if (!validatePCDFile (path, error))
    return false;
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  if (reader.read (path, blob) < 0)
  {
    error = "cannot read '" + path + "' as a PCD file";
    return false;
  }
  static const char *const required[] = {"x", "y", "z", "a1", "a2", "a3", "e1", "e2", "phi", "theta", "psi"};
  for (const char *name : required)
  {
    bool found = false;
    for (const auto &field : blob.fields)
      if (field.name == name)
      {
        found = field.datatype == pcl::PCLPointField::FLOAT32 || field.datatype == pcl::PCLPointField::FLOAT64;
        if (!found)
        {
          error = "'" + path + "': field '" + name + "' is not a floating-point field";
          return false;
        }
      }
    if (!found)
    {
      error = "'" + path + "' is not a superquadric PCD: field '" + name + "' is missing";
      return false;
    }
  }
  if (static_cast<std::size_t> (blob.width) * blob.height * blob.point_step != blob.data.size ())
  {
    error = "'" + path + "': data size does not match WIDTH x HEIGHT";
    return false;
  }
  if (blob.data.empty ())
    return true; // an empty set (PCL 1.13's fromPCLPointCloud2 indexes element 0 even of an empty cloud)
  pcl::PointCloud<PointSuperquadric> cloud;
  pcl::fromPCLPointCloud2 (blob, cloud);
  parts.reserve (cloud.size ());
  for (std::size_t i = 0; i < cloud.size (); ++i)
  {
    SuperquadricPart part;
    std::string why;
    if (!fromPoint (cloud[i], part, &why))
    {
      std::ostringstream msg;
      msg << "'" << path << "': part " << i << ": " << why;
      error = msg.str ();
      parts.clear ();
      return false;
    }
    parts.push_back (part);
  }
  return true;
}

bool
saveSuperquadricPCD (const std::string &path, const std::vector<SuperquadricPart> &parts, std::string &error)
{
  for (std::size_t i = 0; i < parts.size (); ++i)
    if (parts[i].type == PartModelType::SUPERQUADRIC && !parts[i].model.isValid ())
    {
      error = "refusing to write an invalid superquadric (part " + std::to_string (i) + ")";
      return false;
    }
  const pcl::PointCloud<PointSuperquadric> cloud = toCloud (parts);
  if (cloud.empty ())
  {
    // PCL refuses to write empty clouds; write a valid header with no points ourselves.
    return writeFileAtomically (
        path,
        [] (const std::string &tmp) {
          pcl::PCLPointCloud2 blob;
          pcl::toPCLPointCloud2 (pcl::PointCloud<PointSuperquadric> (), blob);
          pcl::PCDWriter writer;
          const std::string header = writer.generateHeaderASCII (blob, Eigen::Vector4f::Zero (),
                                                                 Eigen::Quaternionf::Identity ());
          FILE *f = std::fopen (tmp.c_str (), "w");
          if (!f)
            return false;
          const bool ok = std::fputs ((header + "DATA ascii\n").c_str (), f) >= 0;
          return std::fclose (f) == 0 && ok;
        },
        error);
  }
  return savePCDFileAtomic (path, cloud, error);
}

} // namespace superquadric
} // namespace pcl
