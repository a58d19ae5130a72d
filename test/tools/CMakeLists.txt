# The command-line tools: bad input, round trips, each tool on bundled data, determinism.
# Bad input gets a clear message and exit status 1, never a crash; outputs never clobbered.
add_test(NAME tools_bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_bad_input.sh $<TARGET_FILE_DIR:pcl_sq_fit>)
add_test(NAME tools_fit_sample_roundtrip
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_roundtrip.sh $<TARGET_FILE_DIR:pcl_sq_fit>)
add_test(NAME tools_segment
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_segment.sh $<TARGET_FILE_DIR:pcl_sq_fit> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(tools_segment PROPERTIES TIMEOUT 600)
add_test(NAME tools_recognize
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_recognize.sh $<TARGET_FILE_DIR:pcl_sq_recognize> ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(tools_recognize PROPERTIES TIMEOUT 600 LABELS long)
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
# The human model (data/models/human.json) on Kinect-scale people scans, ground-truth parts (about 25 s).
add_test(NAME tools_human_model
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_human_model.sh $<TARGET_FILE_DIR:pcl_sq_make_sets> ${PROJECT_SOURCE_DIR})
set_tests_properties(tools_human_model PROPERTIES TIMEOUT 600 LABELS long)
add_test(NAME tools_evaluate_segmentation
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_evaluate_segmentation.sh
                 $<TARGET_FILE_DIR:pcl_sq_evaluate_segmentation> ${PROJECT_SOURCE_DIR}/data)

# Every tool on the bad-input corpus in test/bad_input/: exit status 1, a message, no output written or touched.
add_test(NAME tools_bad_input_corpus
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_bad_input_corpus.sh $<TARGET_FILE_DIR:pcl_sq_fit>
                 ${CMAKE_CURRENT_SOURCE_DIR}/bad_input ${PROJECT_SOURCE_DIR}/data)
set_tests_properties(tools_bad_input_corpus PROPERTIES TIMEOUT 1800 LABELS long)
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

pcl_sq_label_tests(tool)
