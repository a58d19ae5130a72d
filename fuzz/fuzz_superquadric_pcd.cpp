/*
 * Fuzz target: the superquadric PCD reader (loadSuperquadricPCD). Every part it accepts must be valid.
 */
#include "fuzz_input_file.h"

#include <pcl/superquadric/io/superquadric_io.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t *data, std::size_t size)
{
  const pcl_sq_fuzz::InputFile file (data, size);
  if (!file.ok ())
    return 0;
  std::vector<pcl::superquadric::SuperquadricPart> parts;
  std::string error;
  if (!pcl::superquadric::loadSuperquadricPCD (file.path (), parts, error))
  {
    if (error.empty ())
      std::abort ();
    return 0;
  }
  for (const auto &part : parts)
  {
    // The reader promises finite values, positive sizes and exponents for superquadrics, and non-negative
    // extents for plane patches (whose a3, e1, e2 are unused).
    const auto &sq = part.model;
    const Eigen::Vector3d a = sq.getSize ();
    const bool plane = part.type == pcl::superquadric::PartModelType::PLANE;
    for (double v : {a[0], a[1], a[2], sq.getEpsilon1 (), sq.getEpsilon2 ()})
      if (!std::isfinite (v))
        std::abort ();
    if (plane ? !(a[0] >= 0 && a[1] >= 0) : !(a.minCoeff () > 0 && sq.getEpsilon1 () > 0 && sq.getEpsilon2 () > 0))
      std::abort ();
  }
  return 0;
}
