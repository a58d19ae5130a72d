cmake_minimum_required(VERSION 3.16)
# C is required: Debian's VTK (pulled in by PCL) fails on MPI::MPI_C without it.
project(pcl_superquadric VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PCL_SQ_BUILD_VISUALIZATION "Build the VTK rendering library and pcl_sq_render" ON)
option(PCL_SQ_BUILD_TOOLS "Build the pcl_sq_* command-line tools" ON)
option(PCL_SQ_BUILD_TESTS "Build the unit tests" ON)
option(PCL_SQ_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PCL_SQ_BUILD_EXAMPLES "Build the example programs" ON)
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
option(PCL_SQ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PCL_SQ_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only; see scripts/fuzz.sh)" OFF)

# Eigen turns off "malloc is already aligned" when it sees __SANITIZE_ADDRESS__ and then frees with its own
# aligned_free, while the (uninstrumented) PCL libraries allocate Eigen objects with plain malloc: objects that
# cross the boundary (RANSAC's model coefficients) were reported as heap-buffer-overflows. Keep PCL's setting.
set(_pcl_sq_eigen_like_pcl EIGEN_MALLOC_ALREADY_ALIGNED=1)
if(PCL_SQ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_compile_definitions(${_pcl_sq_eigen_like_pcl})
  add_link_options(-fsanitize=address,undefined)
endif()
if(PCL_SQ_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PCL_SQ_BUILD_FUZZERS needs clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_compile_definitions(${_pcl_sq_eigen_like_pcl})
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PCL 1.13 REQUIRED COMPONENTS common io sample_consensus search kdtree)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(PCL_SQ_BUILD_TESTS)
  enable_testing()
  include(PclSuperquadricTesting)
endif()

add_subdirectory(pcl_superquadric)
if(PCL_SQ_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(PCL_SQ_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(PCL_SQ_BUILD_TESTS)
  add_subdirectory(test)
endif()
if(PCL_SQ_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(PCL_SQ_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Installable CMake package: find_package(pcl_superquadric) gives pcl_superquadric::pcl_superquadric
# (and pcl_superquadric::pcl_superquadric_visualization when built).
install(EXPORT pcl_superquadricTargets NAMESPACE pcl_superquadric::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_superquadric)
configure_package_config_file(cmake/pcl_superquadricConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pcl_superquadricConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_superquadric)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pcl_superquadricConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pcl_superquadricConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/pcl_superquadricConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_superquadric)
