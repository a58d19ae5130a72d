# The scripts in scripts/ (reports, comparisons with PCL, evaluations) on bundled or shared data.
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
# The human model's bar end to end (scripts/evaluate_people.sh; about 10 minutes). Label "long": the sanitizer
# stage leaves it out (scripts/sanitize.sh), the same code runs there in the shorter tests.
add_test(NAME people_end_to_end
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/people_end_to_end.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE_DIR:pcl_sq_segment>/..)
set_tests_properties(people_end_to_end PROPERTIES TIMEOUT 2400 SKIP_RETURN_CODE 77 LABELS long)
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

pcl_sq_label_tests(tool)
