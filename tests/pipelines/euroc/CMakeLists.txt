# pipelines/euroc/: the EuRoC stereo + IMU pipeline through the CLI (io, stereo, imu, eval plugins).
if(TARGET visionpipe_plugin_io AND TARGET visionpipe_plugin_stereo AND TARGET visionpipe_plugin_imu AND TARGET visionpipe_plugin_eval)
  visionpipe_add_test(euroc_pipeline_test
    SOURCES euroc_pipeline_test.cpp ${PROJECT_SOURCE_DIR}/tests/core/cli/process.cpp
    LIBRARIES nlohmann_json::nlohmann_json)
  add_dependencies(euroc_pipeline_test visionpipe visionpipe_plugin_io visionpipe_plugin_stereo
                   visionpipe_plugin_imu visionpipe_plugin_eval)
else()
  message(STATUS "tests/pipelines/euroc: a plugin it needs is switched off; pipeline test not built")
endif()
