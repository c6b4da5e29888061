visionpipe_add_test(plugin_eval_angle_test SOURCES eval_angle_test.cpp LIBRARIES visionpipe_eval_lib)
# The tests load the built eval plugin through the harness.
add_dependencies(plugin_eval_angle_test visionpipe_plugin_eval)
