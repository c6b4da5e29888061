# The stage's helpers (ground-truth resampling, the error image) called directly from the eval
# library; the common library's PFM codec writes ground truth.
visionpipe_add_test(plugin_eval_disparity_test
  SOURCES eval_disparity_test.cpp
  LIBRARIES visionpipe_eval_lib visionpipe::plugin_common opencv_imgcodecs opencv_imgproc)
# The tests load the built eval, stereo and io plugins through the harness and run the CLI's
# compare and sweep.
add_dependencies(plugin_eval_disparity_test visionpipe visionpipe_plugin_eval visionpipe_plugin_stereo visionpipe_plugin_io)
