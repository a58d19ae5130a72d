# pcl_sq_* command-line tools.
add_library(pcl_sq_tool_common STATIC tool_common.cpp label_options.cpp depth_prior_options.cpp sensor_preset.cpp)
target_link_libraries(pcl_sq_tool_common PUBLIC pcl_superquadric)
target_include_directories(pcl_sq_tool_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

foreach(tool pcl_sq_fit pcl_sq_sample pcl_sq_synth pcl_sq_make_sets pcl_sq_segment pcl_sq_evaluate_segmentation
             pcl_sq_recognize pcl_sq_make_model pcl_sq_learn_model)
  add_executable(${tool} ${tool}.cpp)
  target_link_libraries(${tool} PRIVATE pcl_sq_tool_common)
  install(TARGETS ${tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
target_link_libraries(pcl_sq_make_sets PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(pcl_sq_make_model PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(pcl_sq_learn_model PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(pcl_sq_make_sets PRIVATE PCL_SQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# --- pcl_sq_render (visualization) ---
# Offscreen PNG rendering of a cloud and its parts; only when the VTK visualization library is built.
if(TARGET pcl_superquadric_visualization)
  add_executable(pcl_sq_render ${CMAKE_CURRENT_SOURCE_DIR}/pcl_sq_render.cpp)
  target_link_libraries(pcl_sq_render PRIVATE pcl_superquadric_visualization pcl_sq_tool_common)
  target_compile_options(pcl_sq_render PRIVATE -Wall -Wextra)
  install(TARGETS pcl_sq_render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
# --- pcl_sq_correspondence_grouping (baseline: PCL's correspondence-grouping tutorial) ---
# Needs PCL's features, keypoints/filters and recognition modules, which the core library does not use.
find_package(PCL 1.13 REQUIRED COMPONENTS features filters recognition kdtree search)
add_executable(pcl_sq_correspondence_grouping pcl_sq_correspondence_grouping.cpp)
target_include_directories(pcl_sq_correspondence_grouping SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(pcl_sq_correspondence_grouping PRIVATE pcl_sq_tool_common pcl_features pcl_filters
                      pcl_recognition pcl_kdtree pcl_search nlohmann_json::nlohmann_json)
install(TARGETS pcl_sq_correspondence_grouping RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
