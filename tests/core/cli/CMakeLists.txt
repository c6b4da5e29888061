# The visionpipe binary, run as a separate process. Its fixtures use the io and image plugins.
if(NOT (TARGET visionpipe_plugin_io AND TARGET visionpipe_plugin_image))
  message(STATUS "tests/cli: the io or image plugin is switched off; CLI tests not built")
  return()
endif()

# A plugin whose stage declares metrics, for `describe` (its own folder: never among the real ones).
set(VISIONPIPE_DESCRIBE_FIXTURE_DIR "${PROJECT_BINARY_DIR}/tests/cli-plugins")
visionpipe_add_plugin(describe_fixture SOURCES describe_fixture_plugin.cpp
                      OUTPUT_DIRECTORY "${VISIONPIPE_DESCRIBE_FIXTURE_DIR}" NO_INSTALL)

visionpipe_add_test(cli_test SOURCES cli_test.cpp process.cpp LIBRARIES visionpipe_test_support)
add_dependencies(cli_test visionpipe visionpipe_plugin_io visionpipe_plugin_image visionpipe_plugin_describe_fixture)
target_compile_definitions(cli_test PRIVATE VISIONPIPE_DESCRIBE_FIXTURE_DIR="${VISIONPIPE_DESCRIBE_FIXTURE_DIR}")

# `visionpipe compare` on a synthetic stereo pair (stereo, io and eval plugins); renders the
# report with Debian's chromium.
if(TARGET visionpipe_plugin_stereo AND TARGET visionpipe_plugin_eval)
  visionpipe_add_test(compare_test SOURCES compare_test.cpp process.cpp LIBRARIES opencv_imgcodecs opencv_imgproc visionpipe_test_support)
  add_dependencies(compare_test visionpipe visionpipe_plugin_io visionpipe_plugin_image visionpipe_plugin_stereo
                   visionpipe_plugin_eval)
endif()

# `visionpipe sweep` on sim.scene's measurement pair (sim, image, stereo, eval plugins); renders the
# page with Debian's chromium.
if(TARGET visionpipe_plugin_sim AND TARGET visionpipe_plugin_stereo AND TARGET visionpipe_plugin_eval)
  visionpipe_add_test(sweep_test SOURCES sweep_test.cpp process.cpp LIBRARIES opencv_imgcodecs visionpipe_test_support)
  add_dependencies(sweep_test visionpipe visionpipe_plugin_io visionpipe_plugin_image visionpipe_plugin_sim
                   visionpipe_plugin_stereo visionpipe_plugin_eval)
endif()

# `visionpipe schema` against a real draft-07 validator, as an editor would use it. Debian's
# python3 with python3-jsonschema and python3-yaml (installed by .ci/setup).
find_program(VISIONPIPE_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(VISIONPIPE_PYTHON3)
  execute_process(COMMAND ${VISIONPIPE_PYTHON3} -c "import jsonschema, yaml"
                  RESULT_VARIABLE python_modules_missing OUTPUT_QUIET ERROR_QUIET)
endif()
if(VISIONPIPE_PYTHON3 AND NOT python_modules_missing)
  add_test(NAME cli_schema_validates_pipelines
           COMMAND ${VISIONPIPE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_schema.py
                   $<TARGET_FILE:visionpipe> ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR}/tests/cli-scratch/schema-check
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
else()
  message(WARNING "tests/cli: /usr/bin/python3 with jsonschema and yaml not found "
                  "(apt-get install python3-jsonschema python3-yaml); the schema check is not run")
endif()

# `visionpipe data list|verify` and `--var data`: a catalogue the test writes, the shipped one
# against the shared data, every ${data} path of a shipped pipeline in a catalogued set.
visionpipe_add_test(cli_data_test SOURCES data_test.cpp process.cpp)
add_dependencies(cli_data_test visionpipe)
