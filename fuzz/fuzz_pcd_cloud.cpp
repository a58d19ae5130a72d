/*
 * Fuzz target: what every tool does with an input cloud — the PCD header validation (validatePCDFile) that
 * guards PCL's reader, PCL's reader on what it accepts, the tools' checks (tools/tool_common.cpp loadCloud),
 * and the label extraction of the segmentation evaluation (extractLabels).
 */
#include "fuzz_input_file.h"
#include "tool_common.h"

#include <pcl/superquadric/io/pcd_validation.h>
#include <pcl/superquadric/segmentation/segmentation_evaluation.h>

#include <cstdint>
#include <cstdlib>

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t *data, std::size_t size)
{
  const pcl_sq_fuzz::InputFile file (data, size);
  if (!file.ok ())
    return 0;
  std::string error;
  if (!pcl::superquadric::validatePCDFile (file.path (), error))
  {
    if (error.empty ())
      std::abort ();
    return 0;
  }
  pcl_sq_tools::LoadedCloud cloud;
  if (!pcl_sq_tools::loadCloud (file.path (), cloud))
    return 0;
  std::vector<std::uint32_t> labels;
  if (pcl::superquadric::extractLabels (cloud.blob, labels, error) &&
      labels.size () != static_cast<std::size_t> (cloud.blob.width) * cloud.blob.height)
    std::abort (); // one label per point
  return 0;
}
