# Tests, laid out as the library: test/<module>/ holds the GoogleTest suites of one module (each linking the modules it
# uses), test/tools/ the command-line tools' tests, test/scripts/ the tests of scripts/, test/consumer/ the
# downstream-package check. Labels: "unit" (GoogleTest suites, examples, benchmark smoke runs), "tool" (tools and
# scripts on bundled data, a few seconds to a minute each) and "long" (minutes each); scripts/test.sh --quick runs
# "unit" and "tool" only.
find_package(GTest REQUIRED)
include(GoogleTest)
set(PCL_SQ_TEST_SUPPORT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/support)

# pcl_sq_add_gtest(NAME LIBS lib...): the suite NAME.cpp of the current folder, linked to LIBS, label "unit".
# Real data lives beside the checkout (../shared/data); suites that read it skip when it is absent.
function(pcl_sq_add_gtest name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} pcl_io GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PCL_SQ_TEST_SUPPORT_DIR})
  target_compile_definitions(${name} PRIVATE PCL_SQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             PCL_SQ_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" LABELS unit)
endfunction()

add_subdirectory(common)
add_subdirectory(io)
add_subdirectory(fitting)
add_subdirectory(segmentation)
add_subdirectory(recognition)
add_subdirectory(simulation)
if(TARGET pcl_superquadric_visualization)
  add_subdirectory(visualization)
endif()
if(PCL_SQ_BUILD_TOOLS)
  add_subdirectory(tools)
  add_subdirectory(scripts)
endif()

# The installed CMake package works for a downstream project (install, find_package, build, run).
add_test(NAME consumer_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.sh ${CMAKE_BINARY_DIR})
set_tests_properties(consumer_package PROPERTIES TIMEOUT 600 LABELS long)

