# Unit tests (GoogleTest) and tool tests; run with ctest.
find_package(GTest REQUIRED)
include(GoogleTest)

foreach(name test_superquadric test_fitting test_sac_model test_io test_real_data test_object_model
        test_range_scanner test_part_model_contract test_recover_and_select test_segmentation_evaluation
        test_recognition test_kinect_sensor test_free_space_check
        test_pcd_validation test_object_model_from_fit test_model_learning test_depth_quantisation test_depth_prior
        test_silhouette_prior test_part_grouping test_part_seam)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE pcl_superquadric GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE PCL_SQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endforeach()
# Real data lives beside the checkout (../shared/data); tests skip when it is absent.
target_compile_definitions(test_real_data PRIVATE PCL_SQ_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
target_compile_definitions(test_kinect_sensor PRIVATE PCL_SQ_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

# Tool tests: bad input gets a clear message and exit status 1, never a crash; outputs never clobbered.
add_test(NAME tools_bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_bad_input.sh $<TARGET_FILE_DIR:pcl_sq_fit>)
add_test(NAME tools_fit_sample_roundtrip
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_roundtrip.sh $<TARGET_FILE_DIR:pcl_sq_fit>)
add_test(NAME tools_segment
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_segment.sh $<TARGET_FILE_DIR:pcl_sq_fit> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(tools_segment PROPERTIES TIMEOUT 600)
# The benchmark-set evaluation script, on one bundled scan (its own ground-truth labels).
add_test(NAME segmentation_set_script
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/segmentation_set_script.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE_DIR:pcl_sq_fit>/..)
set_tests_properties(segmentation_set_script PROPERTIES TIMEOUT 600)
# How a segmentation cuts up the people of a people set (scripts/people_part_structure.py).
add_test(NAME people_part_structure
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/people_part_structure.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(people_part_structure PROPERTIES SKIP_RETURN_CODE 77)
# The ground-truth groups that pcl_sq_evaluate_segmentation -merge scores as one region (straight tubes).
add_test(NAME coaxial_part_groups
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/coaxial_part_groups.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(coaxial_part_groups PROPERTIES SKIP_RETURN_CODE 77)
# The experiments report's figures (scripts/recognition_report.py --pick-figures and its figure section).
add_test(NAME recognition_report_figures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/recognition_report_figures.sh $<TARGET_FILE_DIR:pcl_sq_recognize> ${PROJECT_SOURCE_DIR})
set_tests_properties(recognition_report_figures PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
add_test(NAME tools_recognize
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_recognize.sh $<TARGET_FILE_DIR:pcl_sq_recognize> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(tools_recognize PROPERTIES TIMEOUT 600)
# Learned constraints vs Table 3 on a dozen scans made in the test (a reduced scripts/compare_learned_model.sh).
add_test(NAME tools_learn_model
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_learn_model.sh $<TARGET_FILE_DIR:pcl_sq_learn_model> ${PROJECT_SOURCE_DIR})
set_tests_properties(tools_learn_model PROPERTIES TIMEOUT 300)
add_test(NAME tools_learn_model_segmenting
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_learn_model_segmenting.sh $<TARGET_FILE_DIR:pcl_sq_learn_model> ${PROJECT_SOURCE_DIR})
set_tests_properties(tools_learn_model_segmenting PROPERTIES TIMEOUT 600)
add_test(NAME tools_make_sets
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_make_sets.sh $<TARGET_FILE_DIR:pcl_sq_fit> ${PROJECT_SOURCE_DIR}/data/models)
# Every tool with default options on a small Kinect-mode scan (metres, depth-dependent quantised noise).
add_test(NAME tools_kinect
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_kinect.sh $<TARGET_FILE_DIR:pcl_sq_fit> ${PROJECT_SOURCE_DIR}/data/models)
set_tests_properties(tools_kinect PROPERTIES TIMEOUT 300 RESOURCE_LOCK xvfb)
# The human model's bar end to end (scripts/evaluate_people.sh; about 10 minutes). Label "long": the sanitizer
# stage leaves it out (scripts/sanitize.sh), the same code runs there in the shorter tests.
add_test(NAME people_end_to_end
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/people_end_to_end.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE_DIR:pcl_sq_segment>/..)
set_tests_properties(people_end_to_end PROPERTIES TIMEOUT 2400 SKIP_RETURN_CODE 77 LABELS long)
# The human model (data/models/human.json) on Kinect-scale people scans, ground-truth parts (about 25 s).
add_test(NAME tools_human_model
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_human_model.sh $<TARGET_FILE_DIR:pcl_sq_make_sets> ${PROJECT_SOURCE_DIR})
set_tests_properties(tools_human_model PROPERTIES TIMEOUT 600)
add_test(NAME tools_evaluate_segmentation
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_evaluate_segmentation.sh
                 $<TARGET_FILE_DIR:pcl_sq_evaluate_segmentation> ${PROJECT_SOURCE_DIR}/data)

# The installed CMake package works for a downstream project (install, find_package, build, run).
add_test(NAME consumer_package COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.sh ${CMAKE_BINARY_DIR})
set_tests_properties(consumer_package PROPERTIES TIMEOUT 600)

# --- render tests (visualization) ---
# Rendering needs an X display with GLX: run under xvfb-run when it is installed (the tests skip themselves
# when there is no display), and check that pcl_sq_render fails cleanly, never crashes, without one.
if(TARGET pcl_superquadric_visualization)
  find_package(GTest REQUIRED)
  find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOImage)
  find_program(PCL_SQ_XVFB_RUN xvfb-run)

  add_executable(test_render ${CMAKE_CURRENT_SOURCE_DIR}/test_render.cpp)
  target_link_libraries(test_render PRIVATE pcl_superquadric_visualization GTest::gtest_main
                        VTK::CommonCore VTK::CommonDataModel VTK::IOImage)
  vtk_module_autoinit(TARGETS test_render MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOImage)
  if(PCL_SQ_XVFB_RUN AND PCL_SQ_SANITIZE)
    # Under the sanitizers: one more run only when LeakSanitizer's tracer itself crashed at exit (an intermittent
    # runtime fault with this many GL and X threads; leak reports still fail at once). Mesa's llvmpipe renders in
    # the calling thread (LP_NUM_THREADS=0), which leaves the tracer fewer threads to stop.
    add_test(NAME test_render COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/retry_lsan_tracer_crash.sh
                                      ${PCL_SQ_XVFB_RUN} -a $<TARGET_FILE:test_render>)
    set_tests_properties(test_render PROPERTIES ENVIRONMENT "LP_NUM_THREADS=0")
  elseif(PCL_SQ_XVFB_RUN)
    add_test(NAME test_render COMMAND ${PCL_SQ_XVFB_RUN} -a $<TARGET_FILE:test_render>)
  else()
    add_test(NAME test_render COMMAND test_render)
  endif()
  # Concurrent xvfb-run -a calls can race for the same display number: never run two X-starting tests at once.
  set_tests_properties(test_render PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT 300
                       RESOURCE_LOCK xvfb)
  if(TARGET pcl_sq_render)
    add_test(NAME tools_render_focus
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_render_focus.sh $<TARGET_FILE_DIR:pcl_sq_render>
                     ${PROJECT_SOURCE_DIR}/data/scans)
    set_tests_properties(tools_render_focus PROPERTIES TIMEOUT 300 RESOURCE_LOCK xvfb)
    if(TARGET pcl_sq_recognize)
      add_test(NAME tools_recognize_render
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_recognize_render.sh $<TARGET_FILE_DIR:pcl_sq_recognize>
                       ${PROJECT_SOURCE_DIR}/data)
      set_tests_properties(tools_recognize_render PROPERTIES TIMEOUT 300 RESOURCE_LOCK xvfb
                           SKIP_RETURN_CODE 77)
    endif()
    set(_pcl_sq_render_check ${CMAKE_CURRENT_SOURCE_DIR}/render_tool_check.cmake)
    set(_pcl_sq_render_modes no_display no_xvfb bad_input)
    if(PCL_SQ_XVFB_RUN)
      list(APPEND _pcl_sq_render_modes xvfb_fallback)
    endif()
    foreach(_mode IN LISTS _pcl_sq_render_modes)
      add_test(NAME tool_render_${_mode}
               COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:pcl_sq_render>
                       -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/tool_render_${_mode} -DMODE=${_mode}
                       -P ${_pcl_sq_render_check})
      set_tests_properties(tool_render_${_mode} PROPERTIES TIMEOUT 300 RESOURCE_LOCK xvfb)
    endforeach()
  endif()
endif()

# PCL's correspondence-grouping tutorial, part-level (issue 7): our recognition vs the tutorial's SHOT + GC pipeline
# on the tutorial's files in ../shared/data/real/pcl; skipped when they are absent.
if(TARGET pcl_sq_correspondence_grouping AND TARGET pcl_sq_make_model)
  add_test(NAME pcl_tutorial_comparison
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pcl_tutorial_comparison.sh ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE_DIR:pcl_sq_fit>/..)
  set_tests_properties(pcl_tutorial_comparison PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77 RESOURCE_LOCK xvfb)
  if(PCL_SQ_SANITIZE)
    # PCL 1.13 (Debian) is built as C++14, where PCL_MAKE_ALIGNED_OPERATOR_NEW gives pcl::PointCloud Eigen's aligned
    # operator new; this project is C++17, where the macro is empty. GeometricConsistencyGrouping allocates a cloud
    # inside libpcl_recognition (Eigen's aligned_malloc = malloc here) and the shared_ptr deleter instantiated in the
    # tool frees it with the plain sized operator delete: ASan's alloc-dealloc-mismatch, harmless at run time
    # (malloc / free either way) and outside this project's code. Only that one check is off, only for this test.
    set_tests_properties(pcl_tutorial_comparison PROPERTIES
                         ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::alloc_dealloc_mismatch=0")
  endif()
endif()

# --- hardening (issue #6) ---
# Every tool on the bad-input corpus in test/bad_input/: exit status 1, a message, no output written or touched.
add_test(NAME tools_bad_input_corpus
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_bad_input_corpus.sh $<TARGET_FILE_DIR:pcl_sq_fit>
                 ${CMAKE_CURRENT_SOURCE_DIR}/bad_input ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(tools_bad_input_corpus PROPERTIES TIMEOUT 1800)
# Tools with several outputs write all of them or none (sq::AtomicFileSet).
add_test(NAME tools_all_or_nothing
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_all_or_nothing.sh $<TARGET_FILE_DIR:pcl_sq_fit>
                 ${CMAKE_CURRENT_SOURCE_DIR}/bad_input)
set_tests_properties(tools_all_or_nothing PROPERTIES TIMEOUT 600)
# Byte-identical outputs with 1 and 2 threads for the tools not covered by tools_segment / tools_make_sets.
add_test(NAME tools_threads_determinism
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_threads_determinism.sh $<TARGET_FILE_DIR:pcl_sq_fit>
                 ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(tools_threads_determinism PROPERTIES TIMEOUT 900)
