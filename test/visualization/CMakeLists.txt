# Suites of the visualization module, and the render tool's checks.
# Rendering needs an X display with GLX: run under xvfb-run when it is installed (the tests skip themselves
# when there is no display), and check that pcl_sq_render fails cleanly, never crashes, without one.
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOImage)
find_program(PCL_SQ_XVFB_RUN xvfb-run)

add_executable(test_render test_render.cpp)
target_link_libraries(test_render PRIVATE pcl_superquadric_visualization GTest::gtest_main
                      VTK::CommonCore VTK::CommonDataModel VTK::IOImage)
vtk_module_autoinit(TARGETS test_render MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOImage)
if(PCL_SQ_XVFB_RUN AND PCL_SQ_SANITIZE)
  # Under the sanitizers: one more run only when LeakSanitizer's tracer itself crashed at exit (an intermittent
  # runtime fault with this many GL and X threads; leak reports still fail at once). Mesa's llvmpipe renders in
  # the calling thread (LP_NUM_THREADS=0), which leaves the tracer fewer threads to stop.
  add_test(NAME test_render COMMAND bash ${PCL_SQ_TEST_SUPPORT_DIR}/retry_lsan_tracer_crash.sh
                                    ${PCL_SQ_XVFB_RUN} -a $<TARGET_FILE:test_render>)
  set_tests_properties(test_render PROPERTIES ENVIRONMENT "LP_NUM_THREADS=0")
elseif(PCL_SQ_XVFB_RUN)
  add_test(NAME test_render COMMAND ${PCL_SQ_XVFB_RUN} -a $<TARGET_FILE:test_render>)
else()
  add_test(NAME test_render COMMAND test_render)
endif()
# Concurrent xvfb-run -a calls can race for the same display number: never run two X-starting tests at once.
set_tests_properties(test_render PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 300
                     RESOURCE_LOCK xvfb LABELS unit)
if(TARGET pcl_sq_render)
  add_test(NAME tools_render_focus
           COMMAND bash ${PROJECT_SOURCE_DIR}/test/tools/tools_render_focus.sh $<TARGET_FILE_DIR:pcl_sq_render>
                   ${PROJECT_SOURCE_DIR}/data/scans)
  set_tests_properties(tools_render_focus PROPERTIES TIMEOUT 300 RESOURCE_LOCK xvfb LABELS tool)
  if(TARGET pcl_sq_recognize)
    add_test(NAME tools_recognize_render
             COMMAND bash ${PROJECT_SOURCE_DIR}/test/tools/tools_recognize_render.sh $<TARGET_FILE_DIR:pcl_sq_recognize>
                     ${PROJECT_SOURCE_DIR}/data)
    set_tests_properties(tools_recognize_render PROPERTIES TIMEOUT 300 RESOURCE_LOCK xvfb
                         SKIP_RETURN_CODE 77 LABELS long)
  endif()
  set(_pcl_sq_render_check ${PROJECT_SOURCE_DIR}/test/tools/render_tool_check.cmake)
  set(_pcl_sq_render_modes no_display no_xvfb bad_input)
  if(PCL_SQ_XVFB_RUN)
    list(APPEND _pcl_sq_render_modes xvfb_fallback)
  endif()
  foreach(_mode IN LISTS _pcl_sq_render_modes)
    add_test(NAME tool_render_${_mode}
             COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:pcl_sq_render>
                     -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/tool_render_${_mode} -DMODE=${_mode}
                     -P ${_pcl_sq_render_check})
    set_tests_properties(tool_render_${_mode} PROPERTIES TIMEOUT 300 RESOURCE_LOCK xvfb LABELS tool)
  endforeach()
endif()

pcl_sq_label_tests(tool)
