visionpipe_add_test(plugin_eval_trajectory_test SOURCES eval_trajectory_test.cpp)
# The tests load the built eval plugin through the harness.
add_dependencies(plugin_eval_trajectory_test visionpipe_plugin_eval)
