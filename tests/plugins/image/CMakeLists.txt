visionpipe_add_test(plugin_image_test SOURCES image_stages_test.cpp LIBRARIES opencv_imgproc)
# The tests load the built plugin through the harness.
add_dependencies(plugin_image_test visionpipe_plugin_image)
