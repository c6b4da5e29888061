visionpipe_add_test(plugin_detect_test SOURCES detect_stages_test.cpp
                    LIBRARIES visionpipe_detect_lib opencv_imgproc)
# The stage tests load the built plugins through the harness.
add_dependencies(plugin_detect_test visionpipe_plugin_detect)
