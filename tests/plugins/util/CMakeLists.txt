visionpipe_add_test(plugin_util_test SOURCES passthrough_test.cpp gate_test.cpp)
# The test loads the built plugin through the harness.
add_dependencies(plugin_util_test visionpipe_plugin_util)
