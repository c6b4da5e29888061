visionpipe_add_plugin(image
  SOURCES convert.cpp resize.cpp canny.cpp statistics.cpp undistort.cpp plugin.cpp
  LIBRARIES visionpipe::plugin_common opencv_imgproc opencv_calib3d)
