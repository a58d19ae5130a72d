#include "fuzz_input_file.h"

#include <pcl/console/print.h>

namespace pcl_sq_fuzz
{
void
silencePCL ()
{
  static const bool done = (pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS), true);
  (void) done;
}
} // namespace pcl_sq_fuzz
