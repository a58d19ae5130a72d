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

/** Loads a PCD file that must have float x, y, z; prints a clear error and returns false otherwise. */
bool
loadCloud (const std::string &path, LoadedCloud &cloud);

/** True when the cloud has a field of that name. */
bool
hasField (const pcl::PCLPointCloud2 &cloud, const std::string &name);

/** Prints an error and returns false when \a output names the same file as one of \a inputs. */
bool
checkNotOverwritingInputs (const std::string &output, const std::vector<std::string> &inputs);

/** Positional arguments with the given extension, in order. */
std::vector<std::string>
filesWithExtension (int argc, char **argv, const std::string &extension);

/** Prints "[tool] error: message" to stderr and returns 1, for `return fail (...)`. */
int
fail (const std::string &tool, const std::string &message);

} // namespace pcl_sq_tools
