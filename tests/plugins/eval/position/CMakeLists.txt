visionpipe_add_test(plugin_eval_position_test SOURCES eval_position_test.cpp)
# The tests load the built eval plugin through the harness.
add_dependencies(plugin_eval_position_test visionpipe_plugin_eval)
