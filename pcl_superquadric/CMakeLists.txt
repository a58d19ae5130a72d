# The library, one module a folder as in PCL, each its own library that links only the modules below it:
#   common <- io, fitting <- segmentation <- recognition (also <- io);  common <- simulation;  io <- visualization.
# The core modules never use VTK and never need a display; visualization/ is the only one that does.
include(PclSuperquadricModule)
add_subdirectory(common)
add_subdirectory(io)
add_subdirectory(fitting)
add_subdirectory(segmentation)
add_subdirectory(recognition)
add_subdirectory(simulation)

# Umbrella target for downstream users who want every core module: pcl_superquadric::pcl_superquadric.
add_library(pcl_superquadric INTERFACE)
target_link_libraries(pcl_superquadric INTERFACE
  pcl_superquadric_common pcl_superquadric_io pcl_superquadric_fitting pcl_superquadric_segmentation
  pcl_superquadric_recognition pcl_superquadric_simulation)
install(TARGETS pcl_superquadric EXPORT pcl_superquadricTargets)

if(PCL_SQ_BUILD_VISUALIZATION)
  add_subdirectory(visualization)
endif()
