# detect.shape_match (on the service-robot scene's frames) and detect.fuse_regions (hand-made regions).
visionpipe_add_test(plugin_detect_shape_test SOURCES shape_match_test.cpp fuse_regions_test.cpp
                    LIBRARIES visionpipe_detect_lib opencv_imgcodecs)
add_dependencies(plugin_detect_shape_test visionpipe_plugin_detect)
if(TARGET visionpipe_plugin_sim)  # the rendered frames
  add_dependencies(plugin_detect_shape_test visionpipe_plugin_sim)
endif()
