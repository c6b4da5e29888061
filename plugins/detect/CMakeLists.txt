# detect: detect.hough_circle, detect.roi, detect.dnn (YOLO on OpenCV DNN), detect.hsv (colour
# segmentation), detect.shape_match (generalized Hough) and detect.fuse_regions. The circle refinement
# and the detect.dnn / detect.hsv / detect.fuse_regions stages are a static library so that tests and
# the benchmarks call them directly.
add_library(visionpipe_detect_lib STATIC circle_fit.cpp dnn.cpp hsv.cpp fuse_regions.cpp)
target_include_directories(visionpipe_detect_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visionpipe_detect_lib PUBLIC visionpipe::sdk opencv_core PRIVATE opencv_imgproc opencv_dnn)
target_compile_options(visionpipe_detect_lib PRIVATE ${VISIONPIPE_WARNINGS})
set_target_properties(visionpipe_detect_lib PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

visionpipe_add_plugin(detect SOURCES hough_circle.cpp roi.cpp shape_match.cpp plugin.cpp
                      LIBRARIES visionpipe_detect_lib opencv_imgproc opencv_imgcodecs)
