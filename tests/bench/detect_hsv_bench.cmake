# detect.hsv's segmentation at 640x480 against the same OpenCV calls made directly
# (detect_hsv_bench.cpp). The stage's source is compiled in: the plugin is a MODULE library.
add_executable(visionpipe_detect_hsv_bench ${CMAKE_CURRENT_LIST_DIR}/detect_hsv_bench.cpp
               ${PROJECT_SOURCE_DIR}/plugins/detect/hsv.cpp)
target_include_directories(visionpipe_detect_hsv_bench PRIVATE ${PROJECT_SOURCE_DIR}/plugins/detect)
target_link_libraries(visionpipe_detect_hsv_bench PRIVATE visionpipe::sdk benchmark::benchmark opencv_imgproc)
target_compile_options(visionpipe_detect_hsv_bench PRIVATE ${VISIONPIPE_WARNINGS})
