# simulation: the range-scanner simulator (ray casting, part deformation, scene descriptions).
pcl_sq_add_module(simulation
  SOURCES
  src/part_deformation.cpp
  src/range_scanner.cpp
  src/ray_casting.cpp
  src/scene_description.cpp
  PUBLIC pcl_superquadric_common
  PRIVATE nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
