# `cmake --install` into a scratch prefix, then every installed pipeline validated by the installed
# binary: the files the pipelines name (scenes) must be installed where their relative paths lead.
if(NOT TARGET visionpipe_plugin_sim)
  message(STATUS "tests/install: the sim plugin is switched off; install test not built")
  return()
endif()
add_test(NAME install_pipelines_validate
         COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${PROJECT_BINARY_DIR}
                 -DPREFIX=${PROJECT_BINARY_DIR}/tests/install-scratch/prefix
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/validate_installed.cmake)
# Installing copies the plugins and the pipelines: seconds, but give a busy machine room.
set_tests_properties(install_pipelines_validate PROPERTIES TIMEOUT 600)
