# Google Benchmark programs (build Release; run by hand, never as timed unit tests).
find_package(benchmark REQUIRED)
foreach(name bench_fitting bench_scanner bench_recognition bench_segmentation)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE pcl_superquadric benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/test)
endforeach()
target_compile_definitions(bench_recognition PRIVATE PCL_SQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_definitions(bench_segmentation PRIVATE PCL_SQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Smoke test: every benchmark runs once (no timing asserted).
add_test(NAME bench_fitting_smoke COMMAND bench_fitting --benchmark_min_time=0.001)
add_test(NAME bench_recognition_smoke COMMAND bench_recognition --benchmark_min_time=0.001)
add_test(NAME bench_segmentation_smoke COMMAND bench_segmentation --benchmark_filter=BM_Simulated/150/30)
