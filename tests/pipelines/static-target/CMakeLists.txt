# pipelines/static-target/*.yaml validate, differ where they should, pixel-offset meets 2 mm.
if(TARGET visionpipe_plugin_sim)
  visionpipe_add_test(static_target_pipelines_test SOURCES static_target_pipelines_test.cpp)
  add_dependencies(static_target_pipelines_test visionpipe_plugin_sim visionpipe_plugin_stereo
                   visionpipe_plugin_detect visionpipe_plugin_geometry visionpipe_plugin_eval
                   visionpipe_plugin_image visionpipe_plugin_io)
endif()
