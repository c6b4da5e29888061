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

# Loading and validating large pipeline files (the parser tests' stages, no plugin).
add_executable(visionpipe_validate_bench validate_bench.cpp)
target_link_libraries(visionpipe_validate_bench PRIVATE visionpipe::core benchmark::benchmark)
target_include_directories(visionpipe_validate_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/core/pipeline)
target_compile_options(visionpipe_validate_bench PRIVATE ${VISIONPIPE_WARNINGS})

# BM / SGBM through the framework vs OpenCV directly, on Middlebury tsukuba from the shared data.
add_executable(visionpipe_stereo_bench stereo_bench.cpp)
target_link_libraries(visionpipe_stereo_bench PRIVATE visionpipe::core benchmark::benchmark visionpipe_test_support
                      opencv_calib3d opencv_imgcodecs)
target_compile_options(visionpipe_stereo_bench PRIVATE ${VISIONPIPE_WARNINGS})
target_compile_definitions(visionpipe_stereo_bench PRIVATE
  VISIONPIPE_PLUGIN_DIR="${VISIONPIPE_PLUGIN_OUTPUT_DIR}" VISIONPIPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(visionpipe_stereo_bench visionpipe_plugin_stereo)

# The sim.scene renderer: 640x480 stereo pairs (goal >= 30 pairs/s on 2 cores) and a 2448x2048 pair.
if(TARGET visionpipe_sim_lib)
  add_executable(visionpipe_sim_bench sim_bench.cpp)
  target_link_libraries(visionpipe_sim_bench PRIVATE visionpipe_sim_lib benchmark::benchmark)
  target_compile_options(visionpipe_sim_bench PRIVATE ${VISIONPIPE_WARNINGS})
  target_compile_definitions(visionpipe_sim_bench PRIVATE VISIONPIPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The static-target paper's three localisation methods (pipelines/static-target/*.yaml): time per
# frame and accuracy on pre-rendered frames of share/scenes/static_target.yaml.
if(TARGET visionpipe_sim_lib)
  add_executable(visionpipe_static_target_bench static_target_bench.cpp)
  target_link_libraries(visionpipe_static_target_bench PRIVATE visionpipe::core visionpipe_sim_lib benchmark::benchmark)
  target_compile_options(visionpipe_static_target_bench PRIVATE ${VISIONPIPE_WARNINGS})
  target_compile_definitions(visionpipe_static_target_bench PRIVATE
    VISIONPIPE_PLUGIN_DIR="${VISIONPIPE_PLUGIN_OUTPUT_DIR}" VISIONPIPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(visionpipe_static_target_bench visionpipe_plugin_sim visionpipe_plugin_stereo
                   visionpipe_plugin_detect visionpipe_plugin_geometry visionpipe_plugin_eval
                   visionpipe_plugin_image visionpipe_plugin_io)
endif()

# Further benchmarks each bring their own <name>_bench.cmake beside their source, so adding one
# never edits this file.
file(GLOB bench_fragments CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cmake)
list(SORT bench_fragments)
foreach(fragment IN LISTS bench_fragments)
  include(${fragment})
endforeach()
