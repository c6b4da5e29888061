# Tests of the view plugin: the composition directly (static library), both sinks through the
# harness, and both for real: view.web with headless Chromium, view.window on Xvfb.
if(NOT TARGET visionpipe_plugin_view)
  return()
endif()

visionpipe_add_test(plugin_view_test SOURCES compose_test.cpp stage_test.cpp
                    LIBRARIES visionpipe_view_lib PkgConfig::CPP_HTTPLIB nlohmann_json::nlohmann_json
                              opencv_imgcodecs)
add_dependencies(plugin_view_test visionpipe_plugin_view)

visionpipe_add_test(plugin_view_web_pipeline_test
                    SOURCES web_pipeline_test.cpp ${PROJECT_SOURCE_DIR}/tests/core/cli/process.cpp
                    LIBRARIES PkgConfig::CPP_HTTPLIB nlohmann_json::nlohmann_json opencv_imgcodecs
                    TIMEOUT 600)
add_dependencies(plugin_view_web_pipeline_test visionpipe visionpipe_plugin_view visionpipe_plugin_io)

# The window test needs an X server: the whole binary runs under xvfb-run (Debian's xvfb), one
# screen large enough for the window. Without xvfb-run it runs as it is and skips, saying why
# (SKIP_REGULAR_EXPRESSION makes ctest report it skipped, not passed).
add_executable(plugin_view_window_pipeline_test window_pipeline_test.cpp ${PROJECT_SOURCE_DIR}/tests/core/cli/process.cpp)
target_link_libraries(plugin_view_window_pipeline_test PRIVATE GTest::gtest_main GTest::gmock nlohmann_json::nlohmann_json
                      opencv_imgcodecs)
target_compile_options(plugin_view_window_pipeline_test PRIVATE ${VISIONPIPE_WARNINGS})
target_compile_definitions(plugin_view_window_pipeline_test PRIVATE VISIONPIPE_CLI="$<TARGET_FILE:visionpipe>")
add_dependencies(plugin_view_window_pipeline_test visionpipe visionpipe_plugin_view visionpipe_plugin_io)
find_program(VISIONPIPE_XVFB_RUN xvfb-run)
if(VISIONPIPE_XVFB_RUN)
  add_test(NAME plugin_view_window_pipeline
           COMMAND ${VISIONPIPE_XVFB_RUN} --auto-servernum "--server-args=-screen 0 1024x768x24"
                   $<TARGET_FILE:plugin_view_window_pipeline_test>)
else()
  add_test(NAME plugin_view_window_pipeline COMMAND plugin_view_window_pipeline_test)
endif()
set_tests_properties(plugin_view_window_pipeline PROPERTIES
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 600 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
