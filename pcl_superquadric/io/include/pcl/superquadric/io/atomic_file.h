/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#pragma once

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>

#include <functional>
#include <string>
#include <vector>

namespace pcl
{
namespace superquadric
{
/** \brief Write a file atomically: \a writer writes to a temporary file beside \a path, which is then renamed
  * over \a path. On any failure the temporary file is removed and \a path is left untouched.
  * \param[in] path destination
  * \param[in] writer called with the temporary file name; returns true on success
  * \param[out] error the reason on failure
  */
bool
writeFileAtomically (const std::string &path, const std::function<bool (const std::string &)> &writer,
                     std::string &error);

/** \brief Write a text (e.g. JSON) to a file atomically (see writeFileAtomically()).
  * \return true on success; \a error says why otherwise */
bool
writeTextFileAtomically (const std::string &path, const std::string &text, std::string &error);

/** \brief True when the two names refer to the same existing file (same device and inode). */
bool
isSameFile (const std::string &a, const std::string &b);

/** \brief Several output files replaced all-or-nothing: either every destination gets its new content or none
  * changes.
  *
  * Each output is written to the temporary file that add() returns (beside its destination, same extension);
  * commit() then renames them all over their destinations. A destination that is a directory fails the commit
  * before anything is replaced; a rename that fails mid-way restores the destinations replaced so far (kept as
  * hard links, or moved aside where the file system has none) and removes those that did not exist before. On
  * any failure, and when the set is destroyed uncommitted, the temporaries are removed.
  */
class AtomicFileSet
{
public:
  AtomicFileSet () = default;
  AtomicFileSet (const AtomicFileSet &) = delete;
  AtomicFileSet &
  operator= (const AtomicFileSet &) = delete;

  /** \brief Removes the temporaries unless commit() succeeded. */
  ~AtomicFileSet ();

  /** \brief Register an output.
    * \param[in] path destination
    * \return the temporary file to write it to
    */
  std::string
  add (const std::string &path);

  /** \brief Replace every destination by its temporary (see the class description).
    * \param[out] error the reason on failure
    * \return true when every destination was replaced; false when none was
    */
  bool
  commit (std::string &error);

  /** \brief Remove the temporaries, leaving every destination untouched. */
  void
  discard ();

private:
  struct Entry
  {
    std::string path;
    std::string tmp;
  };
  std::vector<Entry> entries_;
};

/** \brief Save a cloud as a binary_compressed PCD file atomically, keeping its sensor origin and orientation.
  * \param[in] path destination
  * \param[in] cloud the cloud
  * \param[out] error the reason on failure
  * \return true on success */
template <typename PointT>
bool
savePCDFileAtomic (const std::string &path, const pcl::PointCloud<PointT> &cloud, std::string &error)
{
  return writeFileAtomically (
      path,
      [&cloud] (const std::string &tmp) { return pcl::io::savePCDFileBinaryCompressed (tmp, cloud) == 0; },
      error);
}

/** \brief Save a generic (any fields) cloud as a binary_compressed PCD file atomically.
  * \param[in] path destination
  * \param[in] cloud the cloud, with all its fields
  * \param[in] origin sensor origin to store in the header (as returned by pcl::io::loadPCDFile)
  * \param[in] orientation sensor orientation to store in the header
  * \param[out] error the reason on failure
  */
bool
savePCDFileAtomic (const std::string &path, const pcl::PCLPointCloud2 &cloud, const Eigen::Vector4f &origin,
                   const Eigen::Quaternionf &orientation, std::string &error);

} // namespace superquadric
} // namespace pcl
