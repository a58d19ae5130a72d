# pcl_sq_add_module(NAME SOURCES src... [PUBLIC deps...] [PRIVATE deps...])
# One library per module folder, as PCL builds pcl_<module>: pcl_superquadric_<NAME> from
# pcl_superquadric/<NAME>/src, headers in pcl_superquadric/<NAME>/include/pcl/superquadric/<NAME>/ (templates in
# impl/), installed and exported as pcl_superquadric::pcl_superquadric_<NAME>.
function(pcl_sq_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target pcl_superquadric_${name})
  add_library(${target} ${ARG_SOURCES})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  set_target_properties(${target} PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  install(TARGETS ${target} EXPORT pcl_superquadricTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/pcl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
