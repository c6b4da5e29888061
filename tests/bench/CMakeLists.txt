# Google Benchmark programs: built by default, never run by ctest (timings are not pass/fail).
if(NOT VISIONPIPE_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)

add_executable(visionpipe_executor_bench executor_bench.cpp)
target_link_libraries(visionpipe_executor_bench PRIVATE visionpipe::core benchmark::benchmark visionpipe_test_support)
target_compile_options(visionpipe_executor_bench PRIVATE ${VISIONPIPE_WARNINGS})
target_compile_definitions(visionpipe_executor_bench PRIVATE
  VISIONPIPE_PLUGIN_DIR="${VISIONPIPE_PLUGIN_OUTPUT_DIR}")
