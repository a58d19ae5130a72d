# Core library: superquadric geometry, fitting, sample consensus model, I/O. No VTK, never needs a display.
add_library(pcl_superquadric
  src/euler_zyz.cpp
  src/superquadric.cpp
  src/surface_sampling.cpp
  src/superquadric_fitting.cpp
  src/atomic_file.cpp
  src/superquadric_io.cpp
  src/pcd_validation.cpp
  src/sample_consensus_model_superquadric.cpp
  # part model families (the segmenter's interface)
  src/part_model_families.cpp
  src/recover_and_select.cpp
  src/depth_prior.cpp
  src/seen_free_space.cpp
  src/region_outline.cpp
  src/silhouette_prior.cpp
  src/depth_quantisation.cpp
  src/superquadric_segmentation.cpp
  # part-level object models (JSON) and forward kinematics
  src/object_model.cpp
  src/forward_kinematics.cpp
  src/object_model_from_fit.cpp
  # range-scanner simulator
  src/scene_description.cpp
  src/ray_casting.cpp
  src/part_deformation.cpp
  src/range_scanner.cpp
  src/segmentation_evaluation.cpp
  src/part_shape_evaluation.cpp
  # part-level recognition: interpretation trees with verification
  src/part_match_constraints.cpp
  src/free_space_check.cpp
  src/interpretation_verification.cpp
  src/interpretation_tree_search.cpp
  src/part_seam.cpp
  src/scene_part_grouping.cpp
  src/support_plane.cpp
  src/interpretation_tree_recognition.cpp
  src/recognition_io.cpp
  # learning a model's constraints from labelled examples
  src/model_learning.cpp
)
target_include_directories(pcl_superquadric PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(pcl_superquadric SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(pcl_superquadric PUBLIC pcl_common pcl_io pcl_sample_consensus pcl_search pcl_kdtree
                      OpenMP::OpenMP_CXX)
# JSON (object models, scene files) is an implementation detail: headers only, not in the public API.
target_link_libraries(pcl_superquadric PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(pcl_superquadric PRIVATE -Wall -Wextra)
# Eigen must not spawn its own threads: parallelism is ours (OpenMP over points and seeds), and results
# must not depend on the thread count.
target_compile_definitions(pcl_superquadric PUBLIC EIGEN_DONT_PARALLELIZE)
# PCL before 1.14 is built as C++14, where PCL_MAKE_ALIGNED_OPERATOR_NEW gives its classes (PointCloud, ...)
# Eigen's aligned operator new/delete. In a C++17 translation unit Eigen leaves that macro empty, so an object
# allocated inside a PCL library and released by a template instantiated here (a shared_ptr's deleter) was freed
# with the global operator delete: ASan's alloc-dealloc-mismatch in GeometricConsistencyGrouping. PCL 1.14 fixed
# it by exporting this definition (PointCloudLibrary/pcl#5793); it is PUBLIC so that our users get it too.
if(PCL_VERSION VERSION_LESS 1.14)
  target_compile_definitions(pcl_superquadric PUBLIC EIGEN_HAS_CXX17_OVERALIGN=0)
endif()
set_target_properties(pcl_superquadric PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

install(TARGETS pcl_superquadric EXPORT pcl_superquadricTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/pcl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(PCL_SQ_BUILD_VISUALIZATION)
  add_subdirectory(visualization)
endif()
