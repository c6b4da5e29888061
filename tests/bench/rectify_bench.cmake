# stereo.rectify on the panoramic rig's fisheye pair (858 x 400 colour views, cv::fisheye maps)
# against cv::remap with the same maps, and the maps' construction (rectify_bench.cpp).
add_executable(visionpipe_rectify_bench ${CMAKE_CURRENT_LIST_DIR}/rectify_bench.cpp)
target_link_libraries(visionpipe_rectify_bench PRIVATE visionpipe::testing visionpipe::plugin_common benchmark::benchmark
                      opencv_calib3d opencv_imgproc)
target_compile_options(visionpipe_rectify_bench PRIVATE ${VISIONPIPE_WARNINGS})
target_compile_definitions(visionpipe_rectify_bench PRIVATE
  VISIONPIPE_PLUGIN_DIR="${VISIONPIPE_PLUGIN_OUTPUT_DIR}" VISIONPIPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(visionpipe_rectify_bench visionpipe_plugin_stereo)
