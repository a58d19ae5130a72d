# A downstream project: proves that the installed package works with find_package.
cmake_minimum_required(VERSION 3.16)
project(pcl_superquadric_consumer LANGUAGES C CXX) # C too: Debian's VTK (via PCL) needs it
set(CMAKE_CXX_STANDARD 17)
find_package(pcl_superquadric REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pcl_superquadric::pcl_superquadric)
if(TARGET pcl_superquadric::pcl_superquadric_visualization)
  target_link_libraries(consumer PRIVATE pcl_superquadric::pcl_superquadric_visualization)
  target_compile_definitions(consumer PRIVATE HAVE_VISUALIZATION)
endif()
