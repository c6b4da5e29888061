visionpipe_add_test(plugin_detect_test SOURCES detect_stages_test.cpp
                    LIBRARIES visionpipe_detect_lib opencv_imgproc)
# The stage tests load the built plugins through the harness.
add_dependencies(plugin_detect_test visionpipe_plugin_detect)

# detect.dnn, detect.hsv and the shape stages have their own folders (tiny networks, colour scenes, rendered frames).
add_subdirectory(dnn)
add_subdirectory(hsv)
add_subdirectory(shape)
