# common: the Superquadric value type, ZYZ angles, math, point types, surface sampling, cloud conversion,
# SuperquadricPart, and the part-level ObjectModel (JSON) with its forward kinematics.
pcl_sq_add_module(common
  SOURCES
  src/euler_zyz.cpp
  src/forward_kinematics.cpp
  src/object_model.cpp
  src/superquadric.cpp
  src/superquadric_part.cpp
  src/surface_sampling.cpp
  PUBLIC pcl_common
  PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(pcl_superquadric_common SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
# Eigen must not spawn its own threads: parallelism is ours (OpenMP over points and seeds), and results
# must not depend on the thread count.
target_compile_definitions(pcl_superquadric_common PUBLIC EIGEN_DONT_PARALLELIZE)
# PCL before 1.14 is built as C++14, where PCL_MAKE_ALIGNED_OPERATOR_NEW gives its classes (PointCloud, ...)
# Eigen's aligned operator new/delete. In a C++17 translation unit Eigen leaves that macro empty, so an object
# allocated inside a PCL library and released by a template instantiated here (a shared_ptr's deleter) was freed
# with the global operator delete: ASan's alloc-dealloc-mismatch in GeometricConsistencyGrouping. PCL 1.14 fixed
# it by exporting this definition (PointCloudLibrary/pcl#5793); it is PUBLIC so that our users get it too.
if(PCL_VERSION VERSION_LESS 1.14)
  target_compile_definitions(pcl_superquadric_common PUBLIC EIGEN_HAS_CXX17_OVERALIGN=0)
endif()
