#include "tool_common.h"

#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/superquadric/io/atomic_file.h>
#include <pcl/superquadric/common/input_limits.h>
#include <pcl/superquadric/io/pcd_validation.h>
#include <pcl/io/pcd_io.h>

#include <chrono>
#include <climits>
#include <sys/wait.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <type_traits>
#include <sys/stat.h>

namespace pcl_sq_tools
{
bool
hasField (const pcl::PCLPointCloud2 &cloud, const std::string &name)
{
  for (const auto &f : cloud.fields)
    if (f.name == name)
      return true;
  return false;
}

namespace
{
/** Refuses a cloud without any finite point, or with a coordinate beyond +-1e15 (see input_limits.h). */
bool
checkCoordinates (const std::string &path, const pcl::PCLPointCloud2 &blob)
{
  std::uint32_t offsets[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k)
    for (const auto &f : blob.fields)
      if (f.name == std::string (1, static_cast<char> ('x' + k)))
        offsets[k] = f.offset;
  const std::size_t n = static_cast<std::size_t> (blob.width) * blob.height;
  std::size_t finite = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    float xyz[3];
    for (int k = 0; k < 3; ++k)
      std::memcpy (&xyz[k], &blob.data[i * blob.point_step + offsets[k]], sizeof (float));
    if (!std::isfinite (xyz[0]) || !std::isfinite (xyz[1]) || !std::isfinite (xyz[2]))
      continue;
    ++finite;
    for (float v : xyz)
      if (!pcl::superquadric::isPlausibleInput (v))
      {
        pcl::console::print_error ("Error: '%s': point %zu has a coordinate of %g, beyond +-1e15: refusing a "
                                   "corrupt or absurdly scaled cloud.\n", path.c_str (), i, static_cast<double> (v));
        return false;
      }
  }
  if (finite == 0)
  {
    pcl::console::print_error ("Error: '%s' has no finite point (%zu points, all NaN or infinite).\n", path.c_str (),
                               n);
    return false;
  }
  return true;
}
} // namespace

bool
loadCloud (const std::string &path, LoadedCloud &cloud, bool allow_empty)
{
  struct stat st {};
  if (::stat (path.c_str (), &st) != 0)
  {
    pcl::console::print_error ("Error: cannot open '%s': no such file.\n", path.c_str ());
    return false;
  }
  std::string error;
  if (!pcl::superquadric::validatePCDFile (path, error))
  {
    pcl::console::print_error ("Error: %s\n", error.c_str ());
    return false;
  }
  pcl::PCDReader reader;
  int version = 0;
  if (reader.read (path, cloud.blob, cloud.origin, cloud.orientation, version) < 0)
  {
    pcl::console::print_error ("Error: '%s' is not a readable PCD file (malformed or truncated).\n", path.c_str ());
    return false;
  }
  for (const char *name : {"x", "y", "z"})
  {
    bool ok = false;
    for (const auto &f : cloud.blob.fields)
      if (f.name == name)
        ok = f.datatype == pcl::PCLPointField::FLOAT32 && f.count == 1;
    if (!ok)
    {
      pcl::console::print_error ("Error: '%s' has no float field '%s'.\n", path.c_str (), name);
      return false;
    }
  }
  if (static_cast<std::size_t> (cloud.blob.width) * cloud.blob.height * cloud.blob.point_step !=
      cloud.blob.data.size ())
  {
    pcl::console::print_error ("Error: '%s': WIDTH x HEIGHT does not match the data.\n", path.c_str ());
    return false;
  }
  if (allow_empty && cloud.blob.data.empty ())
    return true;
  return checkCoordinates (path, cloud.blob);
}

bool
checkNotOverwritingInputs (const std::string &output, const std::vector<std::string> &inputs)
{
  for (const std::string &in : inputs)
    if (output == in || pcl::superquadric::isSameFile (output, in))
    {
      pcl::console::print_error ("Error: refusing to overwrite the input file '%s'.\n", in.c_str ());
      return false;
    }
  return true;
}


namespace
{
double
nowMs ()
{
  return std::chrono::duration<double, std::milli> (std::chrono::steady_clock::now ().time_since_epoch ()).count ();
}
} // namespace

Stage::Stage (const char *what, const std::string &subject) : start_ms_ (nowMs ())
{
  pcl::console::print_highlight ("%s ", what);
  if (!subject.empty ())
    pcl::console::print_value ("%s ", subject.c_str ());
}

void
Stage::done (const std::string &detail)
{
  pcl::console::print_info ("[done, ");
  pcl::console::print_value ("%g", nowMs () - start_ms_);
  pcl::console::print_info (detail.empty () ? " ms]\n" : " ms : %s]\n", detail.c_str ());
}

int
fail (const std::string &tool, const std::string &message)
{
  pcl::console::print_error ("[%s] error: %s\n", tool.c_str (), message.c_str ());
  return 1;
}

int
runSiblingRenderer (const std::string &cloud, const std::string &parts, const std::string &png,
                    const std::vector<std::string> &options)
{
  char self[PATH_MAX];
  const ssize_t len = ::readlink ("/proc/self/exe", self, sizeof (self) - 1);
  if (len <= 0)
    return 1;
  self[len] = '\0';
  std::string dir (self);
  dir = dir.substr (0, dir.find_last_of ('/'));
  const std::string renderer = dir + "/pcl_sq_render";
  std::vector<std::string> args {renderer, cloud};
  if (!parts.empty ())
    args.push_back (parts);
  args.push_back (png);
  args.insert (args.end (), options.begin (), options.end ());
  std::vector<char *> argv;
  for (std::string &a : args)
    argv.push_back (a.data ());
  argv.push_back (nullptr);
  std::fflush (nullptr); // the tool's own output first, then the renderer's
  const pid_t pid = ::fork ();
  if (pid < 0)
    return 1;
  if (pid == 0)
  {
    ::execv (renderer.c_str (), argv.data ());
    ::_exit (127);
  }
  int status = 0;
  if (::waitpid (pid, &status, 0) < 0 || !WIFEXITED (status))
    return 1;
  return WEXITSTATUS (status);
}

} // namespace pcl_sq_tools
