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
)
target_include_directories(pcl_superquadric PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(pcl_superquadric SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(pcl_superquadric PUBLIC pcl_common pcl_io pcl_sample_consensus pcl_search pcl_kdtree
                      OpenMP::OpenMP_CXX)
target_compile_options(pcl_superquadric PRIVATE -Wall -Wextra)
# Eigen must not spawn its own threads: parallelism is ours (OpenMP over points and seeds), and results
# must not depend on the thread count.
target_compile_definitions(pcl_superquadric PUBLIC EIGEN_DONT_PARALLELIZE)
set_target_properties(pcl_superquadric PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

install(TARGETS pcl_superquadric EXPORT pcl_superquadricTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/pcl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(PCL_SQ_BUILD_VISUALIZATION)
  add_subdirectory(visualization)
endif()
