/*
 * Shared helpers of the pcl_sq_* command-line tools (not part of the installed library).
 */
#pragma once

#include <pcl/PCLPointCloud2.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace pcl_sq_tools
{
/** A PCD file as loaded: all fields kept, with the sensor pose from its header. */
struct LoadedCloud
{
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin {Eigen::Vector4f::Zero ()};
  Eigen::Quaternionf orientation {Eigen::Quaternionf::Identity ()};
};

/** Loads a PCD file that must have float x, y, z, at least one finite point (unless \a allow_empty and it has no
  * point at all, e.g. an empty superquadric set) and no coordinate beyond +-1e15; prints a clear error and returns
  * false otherwise. */
bool
loadCloud (const std::string &path, LoadedCloud &cloud, bool allow_empty = false);

/** True when the cloud has a field of that name. */
bool
hasField (const pcl::PCLPointCloud2 &cloud, const std::string &name);

/** Prints an error and returns false when \a output names the same file as one of \a inputs. */
bool
checkNotOverwritingInputs (const std::string &output, const std::vector<std::string> &inputs);

/** A timed stage printed the way PCL's tools do: "> Loading file [done, 12.3 ms : detail]". */
class Stage
{
public:
  /** Starts the clock and prints "> what subject ". */
  Stage (const char *what, const std::string &subject = "");
  /** Prints "[done, T ms : detail]" (or "[done, T ms]" without detail). */
  void
  done (const std::string &detail = "");

private:
  double start_ms_;
};

/** Runs pcl_sq_render from the tool's own directory on a cloud and a superquadric PCD (none when \a parts is
  * empty), writing \a png with the extra \a options (e.g. {"-focus", "parts"} or {"-frame", "framed.pcd"});
  * returns its exit status (1 when it cannot be started). */
int
runSiblingRenderer (const std::string &cloud, const std::string &parts, const std::string &png,
                    const std::vector<std::string> &options);
/** Prints "[tool] error: message" to stderr and returns 1, for `return fail (...)`. */
int
fail (const std::string &tool, const std::string &message);

} // namespace pcl_sq_tools
