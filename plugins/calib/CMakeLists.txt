# calibration_file.cpp is also compiled into the stereo plugin (its rectify stage reads these files).
visionpipe_add_plugin(calib
  SOURCES calibration_file.cpp stereo_calibrate.cpp plugin.cpp
  LIBRARIES opencv_calib3d opencv_imgproc)
