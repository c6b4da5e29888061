visionpipe_add_test(plugin_eval_disparity_test SOURCES eval_disparity_test.cpp LIBRARIES opencv_imgcodecs)
target_include_directories(plugin_eval_disparity_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
# The tests load the built eval and stereo plugins through the harness.
add_dependencies(plugin_eval_disparity_test visionpipe_plugin_eval visionpipe_plugin_stereo)
