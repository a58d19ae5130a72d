/*
 * pcl_superquadric - superquadric part models for the Point Cloud Library.
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include <pcl/superquadric/io/atomic_file.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <vector>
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

namespace
{
/** \a path with \a tag inserted before the extension of its file name: "a/b.pcd" -> "a/b<tag>.pcd". */
std::string
withTag (const std::string &path, const std::string &tag)
{
  const std::string::size_type slash = path.rfind ('/');
  const std::string::size_type dot = path.rfind ('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash) || dot == slash + 1 || dot == 0)
    return path + tag;
  return path.substr (0, dot) + tag + path.substr (dot);
}

bool
exists (const std::string &path, bool &directory)
{
  struct stat st {};
  if (::lstat (path.c_str (), &st) != 0)
    return false;
  directory = S_ISDIR (st.st_mode);
  return true;
}
} // namespace

AtomicFileSet::~AtomicFileSet ()
{
  discard ();
}

std::string
AtomicFileSet::add (const std::string &path)
{
  const std::string tmp =
      withTag (path, ".tmp-" + std::to_string (::getpid ()) + "-" + std::to_string (entries_.size ()));
  entries_.push_back ({path, tmp});
  return tmp;
}

void
AtomicFileSet::discard ()
{
  for (const Entry &entry : entries_)
    std::remove (entry.tmp.c_str ());
  entries_.clear ();
}

bool
AtomicFileSet::commit (std::string &error)
{
  enum class Backup
  {
    NONE,   // the destination did not exist
    LINKED, // a hard link to the previous file; the destination stays in place until replaced
    MOVED   // the previous file renamed aside (no hard links on this file system)
  };
  struct State
  {
    std::string backup;
    Backup kind {Backup::NONE};
    bool replaced {false};
  };
  std::vector<State> states (entries_.size ());
  for (const Entry &entry : entries_)
  {
    bool directory = false;
    if (entry.path.empty () || (exists (entry.path, directory) && directory))
    {
      error = entry.path.empty () ? "empty output file name" : "cannot write '" + entry.path + "': it is a directory";
      discard ();
      return false;
    }
  }
  // Undo everything done so far, newest first, then drop the temporaries.
  const auto roll_back = [&] () {
    for (std::size_t k = entries_.size (); k-- > 0;)
    {
      const State &state = states[k];
      const std::string &path = entries_[k].path;
      if (state.replaced || state.kind == Backup::MOVED)
      {
        if (state.kind != Backup::NONE)
          std::rename (state.backup.c_str (), path.c_str ());
        else
          std::remove (path.c_str ());
      }
      else if (state.kind == Backup::LINKED)
        std::remove (state.backup.c_str ());
    }
    discard ();
  };
  for (std::size_t i = 0; i < entries_.size (); ++i)
  {
    const Entry &entry = entries_[i];
    State &state = states[i];
    bool directory = false;
    if (exists (entry.path, directory))
    {
      state.backup = withTag (entry.path, ".bak-" + std::to_string (::getpid ()) + "-" + std::to_string (i));
      std::remove (state.backup.c_str ());
      if (::link (entry.path.c_str (), state.backup.c_str ()) == 0)
        state.kind = Backup::LINKED;
      else if (std::rename (entry.path.c_str (), state.backup.c_str ()) == 0)
        state.kind = Backup::MOVED;
      else
      {
        error = "cannot keep the previous " + entry.path + " while replacing it: " + std::strerror (errno);
        roll_back ();
        return false;
      }
    }
  }
  for (std::size_t i = 0; i < entries_.size (); ++i)
  {
    const Entry &entry = entries_[i];
    if (std::rename (entry.tmp.c_str (), entry.path.c_str ()) != 0)
    {
      error = "could not rename " + entry.tmp + " to " + entry.path + ": " + std::strerror (errno) +
              " (no output was changed)";
      roll_back ();
      return false;
    }
    states[i].replaced = true;
  }
  for (const State &state : states)
    if (state.kind != Backup::NONE)
      std::remove (state.backup.c_str ());
  entries_.clear ();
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
