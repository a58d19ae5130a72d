/*
 * Fuzz target: scene JSON (parseSceneDescription). Model paths resolve against data/scenes/ of the source
 * tree, so "../models/figurine.json" in a seed loads the real model.
 */
#include <pcl/superquadric/simulation/scene_description.h>

#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t *data, std::size_t size)
{
  const std::string text (reinterpret_cast<const char *> (data), size);
  pcl::superquadric::SceneDescription scene;
  std::string error;
  if (!pcl::superquadric::parseSceneDescription (text, PCL_SQ_SOURCE_DIR "/data/scenes", scene, error) &&
      error.empty ())
    std::abort (); // a rejection must say why
  return 0;
}
