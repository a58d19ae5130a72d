# ctest labels: "unit", "tool" and "long" (see test/CMakeLists.txt); scripts/test.sh --quick runs unit and tool.
# pcl_sq_label_tests(LABEL): gives LABEL to every test of the current folder that has no label yet.
function(pcl_sq_label_tests label)
  get_directory_property(_tests TESTS)
  foreach(_test IN LISTS _tests)
    get_test_property(${_test} LABELS _labels)
    if(NOT _labels)
      set_tests_properties(${_test} PROPERTIES LABELS ${label})
    endif()
  endforeach()
endfunction()
