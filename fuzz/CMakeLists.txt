# libFuzzer targets for every parser of untrusted input (clang only; configured by scripts/fuzz.sh with
# -DPCL_SQ_BUILD_FUZZERS=ON in build-fuzz/). The whole project is compiled with -fsanitize=fuzzer-no-link,
# address,undefined (top-level CMakeLists.txt); the targets link libFuzzer's main.
set(_tools ${PROJECT_SOURCE_DIR}/tools)
add_library(pcl_sq_fuzz_common STATIC fuzz_common.cpp ${_tools}/tool_common.cpp ${_tools}/label_options.cpp)
target_link_libraries(pcl_sq_fuzz_common PUBLIC pcl_superquadric)
target_include_directories(pcl_sq_fuzz_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${_tools})

foreach(target fuzz_object_model fuzz_scene_description fuzz_superquadric_pcd fuzz_pcd_cloud fuzz_label_options)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE pcl_sq_fuzz_common)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_compile_definitions(fuzz_scene_description PRIVATE PCL_SQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
