visionpipe_add_plugin(image
  SOURCES convert.cpp resize.cpp canny.cpp statistics.cpp undistort.cpp imaging_errors.cpp tiles.cpp plugin.cpp
  LIBRARIES visionpipe::plugin_common opencv_imgproc opencv_calib3d)
