visionpipe_add_plugin(calib
  SOURCES stereo_calibrate.cpp perturb.cpp plugin.cpp
  LIBRARIES visionpipe::plugin_common opencv_calib3d opencv_imgproc)
