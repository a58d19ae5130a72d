/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/atomic_file.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sys/stat.h>
#include <unistd.h>

namespace pcl
{
namespace superquadric
{
bool
writeFileAtomically (const std::string &path, const std::function<bool (const std::string &)> &writer,
                     std::string &error)
{
  if (path.empty ())
  {
    error = "empty output file name";
    return false;
  }
  const std::string tmp = path + ".tmp." + std::to_string (::getpid ());
  bool ok = false;
  try
  {
    ok = writer (tmp);
  }
  catch (const std::exception &e)
  {
    error = std::string ("writing failed: ") + e.what ();
    ok = false;
  }
  if (!ok)
  {
    if (error.empty ())
      error = "could not write " + path;
    std::remove (tmp.c_str ());
    return false;
  }
  if (std::rename (tmp.c_str (), path.c_str ()) != 0)
  {
    error = "could not rename " + tmp + " to " + path + ": " + std::strerror (errno);
    std::remove (tmp.c_str ());
    return false;
  }
  return true;
}

bool
isSameFile (const std::string &a, const std::string &b)
{
  struct stat sa {};
  struct stat sb {};
  if (::stat (a.c_str (), &sa) != 0 || ::stat (b.c_str (), &sb) != 0)
    return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

bool
writeTextFileAtomically (const std::string &path, const std::string &text, std::string &error)
{
  return writeFileAtomically (
      path,
      [&text] (const std::string &tmp) {
        std::ofstream out (tmp, std::ios::binary);
        out << text;
        out.close ();
        return static_cast<bool> (out);
      },
      error);
}

bool
savePCDFileAtomic (const std::string &path, const pcl::PCLPointCloud2 &cloud, const Eigen::Vector4f &origin,
                   const Eigen::Quaternionf &orientation, std::string &error)
{
  return writeFileAtomically (
      path,
      [&] (const std::string &tmp) {
        pcl::PCDWriter writer;
        return writer.writeBinaryCompressed (tmp, cloud, origin, orientation) == 0;
      },
      error);
}

} // namespace superquadric
} // namespace pcl
