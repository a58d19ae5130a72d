# simulation: the range-scanner simulator (ray casting, part deformation, scene descriptions).
pcl_sq_add_module(simulation
  SOURCES
  src/part_deformation.cpp
  src/range_scanner.cpp
  src/ray_casting.cpp
  src/scene_description.cpp
  PUBLIC pcl_superquadric_common
  PRIVATE nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
# The JSON schema checks shared with the object-model parser (pcl_superquadric/common/src/json_schema.h), private to
# both libraries: not installed, not in the include interface.
target_include_directories(pcl_superquadric_simulation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common/src)
