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

# BM / SGBM through the framework vs OpenCV directly, on Middlebury tsukuba from the shared data.
add_executable(visionpipe_stereo_bench stereo_bench.cpp)
target_link_libraries(visionpipe_stereo_bench PRIVATE visionpipe::core benchmark::benchmark visionpipe_test_support
                      opencv_calib3d opencv_imgcodecs)
target_compile_options(visionpipe_stereo_bench PRIVATE ${VISIONPIPE_WARNINGS})
target_compile_definitions(visionpipe_stereo_bench PRIVATE
  VISIONPIPE_PLUGIN_DIR="${VISIONPIPE_PLUGIN_OUTPUT_DIR}" VISIONPIPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(visionpipe_stereo_bench visionpipe_plugin_stereo)
