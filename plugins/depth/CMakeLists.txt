visionpipe_add_plugin(depth
  SOURCES sensor_model.cpp linear_model.cpp at_detections.cpp plugin.cpp
  LIBRARIES visionpipe::plugin_common opencv_calib3d opencv_imgproc yaml-cpp)
