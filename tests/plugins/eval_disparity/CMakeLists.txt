# The stage's helpers (ground-truth resampling, the error image) are compiled into the test too,
# with io.disparity_writer's colour mapping and file naming that eval.disparity shares.
visionpipe_add_test(plugin_eval_disparity_test
  SOURCES eval_disparity_test.cpp
          ${PROJECT_SOURCE_DIR}/plugins/eval/disparity_eval.cpp
          ${PROJECT_SOURCE_DIR}/plugins/eval/disparity_shared_stereo_io.cpp
  LIBRARIES opencv_imgcodecs opencv_imgproc)
target_include_directories(plugin_eval_disparity_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
# The tests load the built eval, stereo and stereo_io plugins through the harness.
add_dependencies(plugin_eval_disparity_test visionpipe_plugin_eval visionpipe_plugin_stereo
                 visionpipe_plugin_stereo_io)
