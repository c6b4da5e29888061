# The "test" plugin (stages for executor and harness tests, see test_stages.hpp), built into its own
# folder so that it never shows up among the real plugins, and never installed.
set(VISIONPIPE_TEST_PLUGIN_DIR "${PROJECT_BINARY_DIR}/test-plugins")
visionpipe_add_plugin(test SOURCES test_stages.cpp plugin.cpp
                      OUTPUT_DIRECTORY "${VISIONPIPE_TEST_PLUGIN_DIR}" NO_INSTALL)

# Plugins that crash the process (crash isolation of the plugin scan and of `compare`), each in a
# folder of its own so that no other scan sees them; never installed.
set(VISIONPIPE_CRASH_ON_REGISTER_PLUGIN_DIR "${PROJECT_BINARY_DIR}/test-plugins-crash-on-register")
set(VISIONPIPE_CRASH_IN_PROCESS_PLUGIN_DIR "${PROJECT_BINARY_DIR}/test-plugins-crash-in-process")
visionpipe_add_plugin(test_crash_on_register SOURCES crash_on_register_plugin.cpp
                      OUTPUT_DIRECTORY "${VISIONPIPE_CRASH_ON_REGISTER_PLUGIN_DIR}" NO_INSTALL)
visionpipe_add_plugin(test_crash SOURCES crash_plugin.cpp
                      OUTPUT_DIRECTORY "${VISIONPIPE_CRASH_IN_PROCESS_PLUGIN_DIR}" NO_INSTALL)

# Helpers for test programs (pipeline_builder.hpp, test_number.hpp) and where the test plugin is.
# Linking this also builds the test plugin and the util plugin first.
add_library(visionpipe_test_support INTERFACE)
target_include_directories(visionpipe_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(visionpipe_test_support INTERFACE
  VISIONPIPE_TEST_PLUGIN_DIR="${VISIONPIPE_TEST_PLUGIN_DIR}"
  VISIONPIPE_CRASH_ON_REGISTER_PLUGIN_DIR="${VISIONPIPE_CRASH_ON_REGISTER_PLUGIN_DIR}"
  VISIONPIPE_CRASH_IN_PROCESS_PLUGIN_DIR="${VISIONPIPE_CRASH_IN_PROCESS_PLUGIN_DIR}")
add_dependencies(visionpipe_test_support visionpipe_plugin_test visionpipe_plugin_util
                 visionpipe_plugin_test_crash_on_register visionpipe_plugin_test_crash)
