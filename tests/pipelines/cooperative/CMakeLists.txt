# The cooperative detector pipelines (pipelines/cooperative) run through the visionpipe CLI.
if(NOT (TARGET visionpipe_plugin_io AND TARGET visionpipe_plugin_eval AND TARGET visionpipe_plugin_hogcn
        AND TARGET visionpipe_plugin_sim))
  message(STATUS "tests/plugins/cooperative: the io, eval, hogcn or sim plugin is switched off; not built")
  return()
endif()
visionpipe_add_test(plugin_cooperative_test
  SOURCES cooperative_test.cpp ${PROJECT_SOURCE_DIR}/tests/core/cli/process.cpp
  LIBRARIES opencv_imgcodecs nlohmann_json::nlohmann_json)
add_dependencies(plugin_cooperative_test visionpipe visionpipe_plugin_io visionpipe_plugin_eval
                 visionpipe_plugin_hogcn visionpipe_plugin_sim)

# Two-robot localisation with the depth stages (pipelines/cooperative/two-robots.yaml and
# depth-correction-fit.yaml), through the CLI.
# sanitizer_skip: whole rendered runs and a detector training pipeline (7.8 min of test time under
# ASan + UBSan, about 4 min of CI's wall time); the stages they chain have their own tests, which
# run under the sanitizers.
if(TARGET visionpipe_plugin_depth AND TARGET visionpipe_plugin_geometry)  # io, eval, sim: checked above
  visionpipe_add_test(plugin_cooperative_two_robots_test
    SOURCES two_robots_test.cpp ${PROJECT_SOURCE_DIR}/tests/core/cli/process.cpp
    LIBRARIES opencv_imgcodecs nlohmann_json::nlohmann_json
    LABELS sanitizer_skip)
  add_dependencies(plugin_cooperative_two_robots_test visionpipe visionpipe_plugin_sim visionpipe_plugin_eval
                   visionpipe_plugin_depth visionpipe_plugin_geometry visionpipe_plugin_io)
endif()

# Three-robot chained localisation (three-robots*.yaml) in one process and as three processes over
# DDS (three-robots-processes.yaml's pipelines, launched on this test's own topics).
# sanitizer_skip: four whole runs over 60 frames rendered twice, and three processes (about 1.5
# min in Release); the stages they chain have their own tests, which run under the sanitizers.
if(TARGET visionpipe_plugin_depth AND TARGET visionpipe_plugin_geometry AND TARGET visionpipe_plugin_imu
   AND TARGET visionpipe_plugin_transport)
  visionpipe_add_test(plugin_cooperative_three_robots_test
    SOURCES three_robots_test.cpp ${PROJECT_SOURCE_DIR}/tests/core/cli/process.cpp
    LIBRARIES nlohmann_json::nlohmann_json
    TIMEOUT 900
    LABELS sanitizer_skip)
  add_dependencies(plugin_cooperative_three_robots_test visionpipe visionpipe_plugin_sim visionpipe_plugin_eval
                   visionpipe_plugin_depth visionpipe_plugin_geometry visionpipe_plugin_io visionpipe_plugin_imu
                   visionpipe_plugin_transport)
endif()
