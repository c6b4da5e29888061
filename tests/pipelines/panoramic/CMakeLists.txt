# pipelines/panoramic/: the four-pair pipeline (subgraph instances) through the CLI on a test scene.
if(TARGET visionpipe_plugin_sim AND TARGET visionpipe_plugin_stereo AND TARGET visionpipe_plugin_geometry AND TARGET visionpipe_plugin_eval)
  visionpipe_add_test(panoramic_pipeline_test
    SOURCES panoramic_pipeline_test.cpp ${PROJECT_SOURCE_DIR}/tests/core/cli/process.cpp
    LIBRARIES nlohmann_json::nlohmann_json)
  add_dependencies(panoramic_pipeline_test visionpipe visionpipe_plugin_sim visionpipe_plugin_stereo
                   visionpipe_plugin_geometry visionpipe_plugin_eval)
  # positions.yaml and trajectory.yaml: 80 frames each of eight 858 x 400 cameras, four SGBM matches
  # per frame (about 1 min each in Release on a busy machine); land_underwater.yaml and
  # land_underwater-net.yaml on frames 30-129 (about 2-3 min each), formation.yaml and
  # formation-net.yaml (40 frames each). sanitizer_skip: the stages they chain have their own tests.
  visionpipe_add_test(panoramic_positions_test
    SOURCES panoramic_positions_test.cpp ${PROJECT_SOURCE_DIR}/tests/core/cli/process.cpp
    LIBRARIES nlohmann_json::nlohmann_json
    TIMEOUT 900
    LABELS sanitizer_skip)
  add_dependencies(panoramic_positions_test visionpipe visionpipe_plugin_sim visionpipe_plugin_stereo
                   visionpipe_plugin_geometry visionpipe_plugin_eval)
  if(TARGET visionpipe_plugin_fusion)
    add_dependencies(panoramic_positions_test visionpipe_plugin_fusion)
  endif()
  # The detector variants (positions-{net,hogcn,hsv}.yaml).
  foreach(plugin visionpipe_plugin_detect visionpipe_plugin_hogcn)
    if(TARGET ${plugin})
      add_dependencies(panoramic_positions_test ${plugin})
    endif()
  endforeach()
  # positions-fisheye.yaml on pair I's 20 frames (130 deg fisheye lenses through cv::fisheye).
  visionpipe_add_test(panoramic_fisheye_test
    SOURCES panoramic_fisheye_test.cpp ${PROJECT_SOURCE_DIR}/tests/core/cli/process.cpp
    LIBRARIES nlohmann_json::nlohmann_json
    TIMEOUT 600
    LABELS sanitizer_skip)
  add_dependencies(panoramic_fisheye_test visionpipe visionpipe_plugin_sim visionpipe_plugin_stereo
                   visionpipe_plugin_geometry visionpipe_plugin_eval)
else()
  message(STATUS "tests/pipelines/panoramic: a plugin it needs is switched off; pipeline test not built")
endif()
