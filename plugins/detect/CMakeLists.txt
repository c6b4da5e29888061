# detect: detect.hough_circle, detect.roi, detect.dnn (YOLO on OpenCV DNN) and detect.hsv (colour
# segmentation). The circle refinement is a static library so that tests and the benchmark can call
# it directly.
add_library(visionpipe_detect_lib STATIC circle_fit.cpp)
target_include_directories(visionpipe_detect_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visionpipe_detect_lib PUBLIC visionpipe::sdk opencv_core PRIVATE opencv_imgproc)
target_compile_options(visionpipe_detect_lib PRIVATE ${VISIONPIPE_WARNINGS})
set_target_properties(visionpipe_detect_lib PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

visionpipe_add_plugin(detect SOURCES hough_circle.cpp roi.cpp dnn.cpp hsv.cpp plugin.cpp
                      LIBRARIES visionpipe_detect_lib opencv_imgproc opencv_dnn)
# stereo/stereo_geometry.hpp: the ROI packet type shared with the stereo plugin.
target_include_directories(visionpipe_plugin_detect PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
