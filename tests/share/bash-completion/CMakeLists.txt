# share/bash-completion/completions/visionpipe, run for real: sourced in bash with Debian's
# bash-completion helpers, completing command lines against this build's binary and plugins.
if(NOT (TARGET visionpipe_plugin_io AND TARGET visionpipe_plugin_image))
  message(STATUS "tests/share/bash-completion: the io or image plugin is switched off; completion test not built")
  return()
endif()
find_program(VISIONPIPE_BASH bash)
if(NOT VISIONPIPE_BASH OR NOT EXISTS /usr/share/bash-completion/bash_completion)
  message(WARNING "tests/share/bash-completion: bash or bash-completion missing (apt-get install bash-completion); "
                  "the completion test is not run")
  return()
endif()
add_test(NAME bash_completion_completes_commands_options_stages_nodes
         COMMAND ${VISIONPIPE_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/completion_test.sh
                 ${PROJECT_SOURCE_DIR}/share/bash-completion/completions/visionpipe
                 $<TARGET_FILE:visionpipe>
                 ${PROJECT_BINARY_DIR}/tests/cli-plugins
                 ${PROJECT_BINARY_DIR}/tests/completion-scratch
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
