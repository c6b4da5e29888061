# Stage tests of the stereo and stereo_io plugins (loaded through the harness). The calibration
# file writer is compiled in to make calibration files for stereo.rectify.
visionpipe_add_test(plugin_stereo_test
  SOURCES stereo_test.cpp stereo_io_test.cpp ${PROJECT_SOURCE_DIR}/plugins/calib/calibration_file.cpp
  LIBRARIES opencv_calib3d opencv_imgcodecs opencv_imgproc opencv_ximgproc)
target_include_directories(plugin_stereo_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
add_dependencies(plugin_stereo_test visionpipe_plugin_stereo visionpipe_plugin_stereo_io)
