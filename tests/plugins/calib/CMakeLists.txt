# The calibration file reader is the common library's; the stages are loaded from the built
# plugins through the harness.
visionpipe_add_test(plugin_calib_test
  SOURCES calib_test.cpp
  LIBRARIES visionpipe::plugin_common opencv_calib3d opencv_imgcodecs opencv_imgproc)
add_dependencies(plugin_calib_test visionpipe_plugin_calib visionpipe_plugin_stereo)
