# The shipped detect pipelines need python3 + python3-onnx for the tiny ONNX network (see
# tests/plugins/detect/dnn/CMakeLists.txt).
find_program(VISIONPIPE_DNN_TEST_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT VISIONPIPE_DNN_TEST_PYTHON3)
  set(VISIONPIPE_DNN_TEST_PYTHON3 /usr/bin/python3)
endif()
# The shipped detect.dnn / detect.hsv pipelines (panoramic/detector-yolo, detect/ball-hsv) through
# the CLI; they also need the sim, io and eval plugins.
if(TARGET visionpipe_plugin_sim AND TARGET visionpipe_plugin_io AND TARGET visionpipe_plugin_eval)
  visionpipe_add_test(plugin_detect_pipelines_test
    SOURCES detect_pipelines_test.cpp ${PROJECT_SOURCE_DIR}/tests/core/cli/process.cpp
    LIBRARIES nlohmann_json::nlohmann_json)
  target_compile_definitions(plugin_detect_pipelines_test PRIVATE VISIONPIPE_PYTHON3="${VISIONPIPE_DNN_TEST_PYTHON3}")
  add_dependencies(plugin_detect_pipelines_test visionpipe visionpipe_plugin_detect visionpipe_plugin_sim
                   visionpipe_plugin_io visionpipe_plugin_eval)
else()
  message(STATUS "tests/pipelines/detect: the sim, io or eval plugin is switched off; pipeline test not built")
endif()
