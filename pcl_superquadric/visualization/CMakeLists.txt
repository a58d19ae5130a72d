# Visualization library: offscreen VTK rendering of clouds and their superquadric parts to PNG.
# Pure VTK (no PCLVisualizer). Debian's VTK 9.1 renders through GLX only, so rendering needs an X display
# (Xvfb is fine); displayAvailable() checks for one with Xlib before any VTK object is created.
set(PCL_SQ_VTK_COMPONENTS
  CommonCore
  CommonDataModel
  CommonExecutionModel
  IOImage
  RenderingCore
  RenderingOpenGL2)
find_package(VTK REQUIRED COMPONENTS ${PCL_SQ_VTK_COMPONENTS})
find_package(X11 REQUIRED)
# GLX directly (not only through VTK): the library checks the display's GLX before VTK touches it, because
# VTK 9.1 aborts the process on GLX failures (src/x_connection.h).
find_package(OpenGL REQUIRED COMPONENTS GLX)

# Space-separated list for find_dependency(VTK COMPONENTS ...) in cmake/pcl_superquadricConfig.cmake.in,
# which is configured at the top level (hence the cache, visible from every directory).
string(REPLACE ";" " " _pcl_sq_vtk_components_str "${PCL_SQ_VTK_COMPONENTS}")
set(PCL_SQ_VTK_COMPONENTS_STR "${_pcl_sq_vtk_components_str}" CACHE INTERNAL
    "VTK components needed by pcl_superquadric_visualization")
set(PCL_SQ_VTK_COMPONENTS_STR "${_pcl_sq_vtk_components_str}" PARENT_SCOPE)

set(_pcl_sq_vtk_targets)
foreach(_component IN LISTS PCL_SQ_VTK_COMPONENTS)
  list(APPEND _pcl_sq_vtk_targets VTK::${_component})
endforeach()

add_library(pcl_superquadric_visualization SHARED
  src/camera_framing.cpp
  src/cloud_decoding.cpp
  src/display.cpp
  src/palette.cpp
  src/render_process.cpp
  src/scene_renderer.cpp
  src/tessellation.cpp
)
target_include_directories(pcl_superquadric_visualization PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The public headers use no VTK, X11 or GLX types: all stay private to the shared library.
target_link_libraries(pcl_superquadric_visualization
  PUBLIC pcl_superquadric_io
  PRIVATE ${_pcl_sq_vtk_targets} X11::X11 OpenGL::GLX ${CMAKE_DL_LIBS})
target_compile_options(pcl_superquadric_visualization PRIVATE -Wall -Wextra)
set_target_properties(pcl_superquadric_visualization PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# Without the module autoinit, vtkRenderWindow::New () etc. return objects without an OpenGL backend.
vtk_module_autoinit(TARGETS pcl_superquadric_visualization MODULES ${_pcl_sq_vtk_targets})

install(TARGETS pcl_superquadric_visualization EXPORT pcl_superquadricTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/pcl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
