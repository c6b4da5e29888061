# The depth stages through the one-stage harness (the built depth plugin).
visionpipe_add_test(plugin_depth_test SOURCES depth_stages_test.cpp LIBRARIES opencv_imgcodecs opencv_imgproc)
add_dependencies(plugin_depth_test visionpipe_plugin_depth)
