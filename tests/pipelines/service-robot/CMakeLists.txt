# pipelines/service-robot/*.yaml validate; the coarse (ceiling camera), precise (head stereo) and
# hierarchical (the hand-over) localizations and the plate's angle meet their goals.
if(TARGET visionpipe_plugin_sim)
  # sanitizer_skip: six whole pipelines over 50 rendered frames of three cameras (about 2.5 min in
# Release, several times that under ASan); their stages' own tests run under the sanitizers.
  visionpipe_add_test(service_robot_pipelines_test SOURCES service_robot_pipelines_test.cpp LABELS sanitizer_skip)
  add_dependencies(service_robot_pipelines_test visionpipe_plugin_sim visionpipe_plugin_detect
                   visionpipe_plugin_geometry visionpipe_plugin_eval visionpipe_plugin_image visionpipe_plugin_io
                   visionpipe_plugin_stereo visionpipe_plugin_util)
endif()
