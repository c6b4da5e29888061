# detect.hsv's segmentation at 640x480 against the same OpenCV calls made directly
# (detect_hsv_bench.cpp). The stage comes from the detect library.
add_executable(visionpipe_detect_hsv_bench ${CMAKE_CURRENT_LIST_DIR}/detect_hsv_bench.cpp)
target_link_libraries(visionpipe_detect_hsv_bench PRIVATE visionpipe_detect_lib benchmark::benchmark opencv_imgproc)
target_compile_options(visionpipe_detect_hsv_bench PRIVATE ${VISIONPIPE_WARNINGS})
