# pcl_sq_* command-line tools; each links the library modules it uses.
# Helpers of every tool (loading, stages, the option table) and of the tools that segment a range image.
add_library(pcl_sq_tool_common STATIC tool_common.cpp option_table.cpp label_options.cpp)
target_link_libraries(pcl_sq_tool_common PUBLIC pcl_superquadric_io)
target_include_directories(pcl_sq_tool_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
add_library(pcl_sq_tool_segmenting STATIC depth_prior_options.cpp sensor_preset.cpp)
target_link_libraries(pcl_sq_tool_segmenting PUBLIC pcl_sq_tool_common pcl_superquadric_segmentation)

# pcl_sq_add_tool(NAME LIBS lib...)
function(pcl_sq_add_tool name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE pcl_sq_tool_common ${ARG_LIBS})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()
pcl_sq_add_tool(pcl_sq_fit LIBS pcl_superquadric_fitting pcl_sq_tool_segmenting)
pcl_sq_add_tool(pcl_sq_sample LIBS pcl_superquadric_common)
pcl_sq_add_tool(pcl_sq_synth LIBS pcl_superquadric_simulation)
pcl_sq_add_tool(pcl_sq_make_sets LIBS pcl_superquadric_simulation)
pcl_sq_add_tool(pcl_sq_segment LIBS pcl_sq_tool_segmenting)
pcl_sq_add_tool(pcl_sq_evaluate_segmentation LIBS pcl_superquadric_segmentation)
pcl_sq_add_tool(pcl_sq_recognize LIBS pcl_superquadric_recognition pcl_sq_tool_segmenting)
pcl_sq_add_tool(pcl_sq_make_model LIBS pcl_superquadric_recognition)
pcl_sq_add_tool(pcl_sq_learn_model LIBS pcl_superquadric_recognition pcl_sq_tool_segmenting)
target_link_libraries(pcl_sq_make_sets PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(pcl_sq_make_model PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(pcl_sq_learn_model PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(pcl_sq_make_sets PRIVATE PCL_SQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# --- pcl_sq_render (visualization) ---
# Offscreen PNG rendering of a cloud and its parts; only when the VTK visualization library is built.
if(TARGET pcl_superquadric_visualization)
  pcl_sq_add_tool(pcl_sq_render LIBS pcl_superquadric_visualization)
endif()
# --- pcl_sq_correspondence_grouping (baseline: PCL's correspondence-grouping tutorial) ---
# Needs PCL's features, keypoints/filters and recognition modules, which the core library does not use.
find_package(PCL 1.13 REQUIRED COMPONENTS features filters recognition kdtree search)
pcl_sq_add_tool(pcl_sq_correspondence_grouping)
target_include_directories(pcl_sq_correspondence_grouping SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(pcl_sq_correspondence_grouping PRIVATE pcl_features pcl_filters
                      pcl_recognition pcl_kdtree pcl_search nlohmann_json::nlohmann_json)
