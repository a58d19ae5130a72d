# Short example programs, one per feature; built in CI and run on the bundled data by ctest.
foreach(name fit_superquadric ransac_superquadric object_model_kinematics simulate_scan recognize_figurine
             make_single_part_model learn_model_constraints free_space_check segment_and_evaluate
             smooth_quantised_depth depth_prior part_grouping part_seams unseen_wildcards support_plane)
  add_executable(example_${name} ${name}.cpp)
  target_link_libraries(example_${name} PRIVATE pcl_superquadric)
endforeach()
if(PCL_SQ_BUILD_TESTS)
  add_test(NAME example_fit_superquadric
           COMMAND example_fit_superquadric ${PROJECT_SOURCE_DIR}/data/clouds/superellipsoid_one_sided.pcd)
  set_tests_properties(example_fit_superquadric PROPERTIES PASS_REGULAR_EXPRESSION "robust: a=")
  add_test(NAME example_ransac_superquadric
           COMMAND example_ransac_superquadric ${PROJECT_SOURCE_DIR}/data/clouds/superellipsoid_one_sided.pcd 0.003)
  set_tests_properties(example_ransac_superquadric PROPERTIES PASS_REGULAR_EXPRESSION "inliers [0-9]+")
  add_test(NAME example_object_model_kinematics
           COMMAND example_object_model_kinematics ${PROJECT_SOURCE_DIR}/data/models/figurine.json)
  set_tests_properties(example_object_model_kinematics PROPERTIES PASS_REGULAR_EXPRESSION "head: centre")
  add_test(NAME example_simulate_scan COMMAND example_simulate_scan ${PROJECT_SOURCE_DIR}/data/scenes/table_primitives.json)
  set_tests_properties(example_simulate_scan PROPERTIES PASS_REGULAR_EXPRESSION "450x450 scan: [0-9]+ hits")
  add_test(NAME example_recognize_figurine
           COMMAND example_recognize_figurine ${PROJECT_SOURCE_DIR}/data/models/figurine.json
                   ${PROJECT_SOURCE_DIR}/data/scans/complex_scene02.gt.pcd)
  set_tests_properties(example_recognize_figurine PROPERTIES PASS_REGULAR_EXPRESSION "2 detection\\(s\\)")
  add_test(NAME example_recognize_figurine_scan
           COMMAND example_recognize_figurine ${PROJECT_SOURCE_DIR}/data/models/figurine.json
                   ${PROJECT_SOURCE_DIR}/data/scans/complex_scene02.gt.pcd ${PROJECT_SOURCE_DIR}/data/scans/complex_scene02.pcd)
  set_tests_properties(example_recognize_figurine_scan PROPERTIES
                       PASS_REGULAR_EXPRESSION "real matches, torso at [^\n]*, [0-9.e-]+ of its visible surface in free space")
  add_test(NAME example_make_single_part_model
           COMMAND example_make_single_part_model ${PROJECT_SOURCE_DIR}/data/clouds/superellipsoid_one_sided.pcd)
  set_tests_properties(example_make_single_part_model PROPERTIES PASS_REGULAR_EXPRESSION "1 detection\\(s\\), centre")
  add_test(NAME example_learn_model_constraints
           COMMAND example_learn_model_constraints ${PROJECT_SOURCE_DIR}/data/models/figurine.json
                   ${PROJECT_SOURCE_DIR}/data/scans/isolated_walking_view1.pcd)
  set_tests_properties(example_learn_model_constraints PROPERTIES PASS_REGULAR_EXPRESSION "head volume: 1 observations, observed")
  add_test(NAME example_free_space_check
           COMMAND example_free_space_check ${PROJECT_SOURCE_DIR}/data/scans/complex_scene02.pcd
                   ${PROJECT_SOURCE_DIR}/data/scans/complex_scene02.gt.pcd)
  set_tests_properties(example_free_space_check PROPERTIES PASS_REGULAR_EXPRESSION "part 1 moved: (0\\.[3-9]|1\\.00)")
  add_test(NAME example_segment_and_evaluate
           COMMAND example_segment_and_evaluate ${PROJECT_SOURCE_DIR}/data/scans/isolated_walking_view1.pcd
                   ${PROJECT_SOURCE_DIR}/data/scans/isolated_walking_view1.gt.pcd)
  set_tests_properties(example_segment_and_evaluate PROPERTIES PASS_REGULAR_EXPRESSION "correct [1-9].*\n  part [0-9]+ as [0-9]+: volume x")
  add_test(NAME example_support_plane
           COMMAND example_support_plane ${PROJECT_SOURCE_DIR}/data/models/figurine_segmented.json
                   ${PROJECT_SOURCE_DIR}/data/scans/isolated_walking_view1.pcd)
  set_tests_properties(example_support_plane PROPERTIES PASS_REGULAR_EXPRESSION
                       "support plane: part [0-9]+[^\n]*\nstanding on it: 1 detection\\(s\\), up axis [0-9.e-]+ degrees[^\n]*\nsupport turned over: [1-9][0-9]* interpretation\\(s\\) refused at the support stage, the upright reading refused")
  add_test(NAME example_unseen_wildcards
           COMMAND example_unseen_wildcards ${PROJECT_SOURCE_DIR}/data/models/figurine.json
                   ${PROJECT_SOURCE_DIR}/data/scans/complex_scene02.gt.pcd ${PROJECT_SOURCE_DIR}/data/scans/complex_scene02.pcd)
  set_tests_properties(example_unseen_wildcards PROPERTIES PASS_REGULAR_EXPRESSION
                       "as scanned: on: accepted, off: accepted\nsomething in front of the head: on: accepted, off: accepted\nthe sensor saw past the head: on: free_space \\(wildcard 'head'[^\n]*\\), off: accepted")
  add_test(NAME example_smooth_quantised_depth
           COMMAND example_smooth_quantised_depth ${PROJECT_SOURCE_DIR}/data/scenes/person_kinect.json)
  set_tests_properties(example_smooth_quantised_depth PROPERTIES PASS_REGULAR_EXPRESSION
                       "smoothed: [0-9]+ parts[^\n]*, [1-9][0-9]* points smoothed\n.*one segment: [0-9]+ as scanned, [0-9]+ smoothed \\(more whole")
  add_test(NAME example_depth_prior
           COMMAND example_depth_prior ${PROJECT_SOURCE_DIR}/data/scenes/person_kinect.json)
  set_tests_properties(example_depth_prior PROPERTIES PASS_REGULAR_EXPRESSION
                       "torso +half depth [0-9.]+ m: [0-9.]+ without the prior, [0-9.]+ with it\n.*of [1-9][0-9]* body parts, more than 1\\.5 times too deep: [0-9]+ without the depth prior, [0-9]+ with it \\(fewer with the prior\\)")
  add_test(NAME example_part_grouping
           COMMAND example_part_grouping ${PROJECT_SOURCE_DIR}/data/scans/isolated_walking_view1.gt.pcd
                   ${PROJECT_SOURCE_DIR}/data/scans/isolated_walking_view1.pcd 2)
  set_tests_properties(example_part_grouping PROPERTIES PASS_REGULAR_EXPRESSION
                       "group 2\\+11: RMS.*\nwithout part grouping: 1 detection\\(s\\), body matched to (2|11)\nwith part grouping: 1 detection\\(s\\), body matched to 2 11\n")
  add_test(NAME example_part_seams
           COMMAND example_part_seams ${PROJECT_SOURCE_DIR}/data/scans/isolated_walking_view1.pcd)
  set_tests_properties(example_part_seams PROPERTIES PASS_REGULAR_EXPRESSION
                       "seam [0-9]+-[0-9]+: [1-9][0-9]* contacts.*\n[1-9][0-9]* seams, [1-9][0-9]* fold inward by more than 10 degrees")
  pcl_sq_label_tests(unit)
endif()
