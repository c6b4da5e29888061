visionpipe_add_plugin(image
  SOURCES convert.cpp resize.cpp canny.cpp statistics.cpp imaging_errors.cpp plugin.cpp
  LIBRARIES opencv_imgproc)
