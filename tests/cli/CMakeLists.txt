# The visionpipe binary, run as a separate process. Its fixtures use the io and image plugins.
if(TARGET visionpipe_plugin_io AND TARGET visionpipe_plugin_image)
  visionpipe_add_test(cli_test SOURCES cli_test.cpp process.cpp)
  add_dependencies(cli_test visionpipe visionpipe_plugin_io visionpipe_plugin_image)
else()
  message(STATUS "tests/cli: the io or image plugin is switched off; CLI tests not built")
endif()
