/*
 * Fuzz target: object model JSON (parseObjectModel), then what the tools do with a model that loads:
 * write it back (toJson), read that again, and pose it (forwardKinematics).
 */
#include <pcl/superquadric/common/object_model.h>

#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t *data, std::size_t size)
{
  const std::string text (reinterpret_cast<const char *> (data), size);
  pcl::superquadric::ObjectModel model;
  std::string error;
  if (!pcl::superquadric::parseObjectModel (text, model, error))
  {
    if (error.empty ())
      std::abort (); // a rejection must say why
    return 0;
  }
  pcl::superquadric::ObjectModel again;
  if (!pcl::superquadric::parseObjectModel (pcl::superquadric::toJson (model), again, error))
    std::abort (); // toJson must produce a model that parses
  (void) pcl::superquadric::forwardKinematics (model, Eigen::Isometry3d::Identity ());
  return 0;
}
