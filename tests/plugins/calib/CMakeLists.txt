# The calibration file reader is compiled in (plugin code is not linkable); the stages are loaded
# from the built plugins through the harness.
visionpipe_add_test(plugin_calib_test
  SOURCES calib_test.cpp ${PROJECT_SOURCE_DIR}/plugins/calib/calibration_file.cpp
  LIBRARIES opencv_calib3d opencv_imgcodecs opencv_imgproc)
target_include_directories(plugin_calib_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
add_dependencies(plugin_calib_test visionpipe_plugin_calib visionpipe_plugin_stereo)
