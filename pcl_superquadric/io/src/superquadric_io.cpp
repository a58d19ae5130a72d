/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/io/superquadric_io.h>
#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/io/pcd_validation.h>

#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <sstream>

namespace pcl
{
namespace superquadric
{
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
