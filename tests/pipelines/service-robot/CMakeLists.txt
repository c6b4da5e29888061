# pipelines/service-robot/*.yaml validate; the coarse (ceiling camera), precise (head stereo) and
# hierarchical (the hand-over) localizations and the plate's angle meet their goals.
if(TARGET visionpipe_plugin_sim)
  visionpipe_add_test(service_robot_pipelines_test SOURCES service_robot_pipelines_test.cpp)
  add_dependencies(service_robot_pipelines_test visionpipe_plugin_sim visionpipe_plugin_detect
                   visionpipe_plugin_geometry visionpipe_plugin_eval visionpipe_plugin_image visionpipe_plugin_io
                   visionpipe_plugin_stereo visionpipe_plugin_util)
endif()
