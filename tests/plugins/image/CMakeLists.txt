visionpipe_add_test(plugin_image_test SOURCES image_stages_test.cpp LIBRARIES opencv_imgproc)
# The tests load the built plugin through the harness.
add_dependencies(plugin_image_test visionpipe_plugin_image)

# image.undistort (writes a stereo calibration with the common library's writer).
visionpipe_add_test(plugin_image_undistort_test SOURCES undistort_test.cpp
  LIBRARIES visionpipe::plugin_common opencv_calib3d opencv_imgproc)
add_dependencies(plugin_image_undistort_test visionpipe_plugin_image)

visionpipe_add_test(plugin_image_imaging_errors_test SOURCES imaging_errors_test.cpp LIBRARIES opencv_imgproc)
add_dependencies(plugin_image_imaging_errors_test visionpipe_plugin_image)
