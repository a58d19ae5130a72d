#include "fuzz_input_file.h"

#include <pcl/console/print.h>

namespace pcl_sq_fuzz
{
void
silencePCL ()
{
  pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS);
}
} // namespace pcl_sq_fuzz
