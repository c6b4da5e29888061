# Time per pair of stereo.gc (bt / census), stereo.sgm (alone and with stereo.support_points' prior)
# and OpenCV's StereoSGBM in one run, at
# 320x240 and 450x375, 1 and 2 threads (matchers_bench.cpp).
add_executable(visionpipe_matchers_bench ${CMAKE_CURRENT_LIST_DIR}/matchers_bench.cpp)
target_link_libraries(visionpipe_matchers_bench PRIVATE visionpipe_stereo_gc_lib visionpipe_stereo_sgm_lib
                      visionpipe_stereo_matcher_lib
                      benchmark::benchmark opencv_calib3d opencv_imgcodecs opencv_imgproc)
target_compile_options(visionpipe_matchers_bench PRIVATE ${VISIONPIPE_WARNINGS})
target_compile_definitions(visionpipe_matchers_bench PRIVATE VISIONPIPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
