find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
visionpipe_add_test(plugin_eval_top_view_test SOURCES top_view_test.cpp LIBRARIES opencv_imgcodecs)
# The tests load the built eval plugin through the harness.
add_dependencies(plugin_eval_top_view_test visionpipe_plugin_eval)
