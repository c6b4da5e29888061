# visionpipe_add_plugin(<name> SOURCES <files...> [LIBRARIES <targets...>]
#                       [OUTPUT_DIRECTORY <dir>] [NO_INSTALL])
#
# Builds a visionpipe plugin: a MODULE library named visionpipe-<name>.so with hidden visibility,
# linked to the SDK and to LIBRARIES (privately), written to the plugin folder (or OUTPUT_DIRECTORY)
# and installed to lib/visionpipe/plugins unless NO_INSTALL (test fixtures). Works in the visionpipe
# tree and in projects that did find_package(visionpipe).
function(visionpipe_add_plugin name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES")
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "visionpipe_add_plugin(${name}): SOURCES is required")
  endif()
  set(target visionpipe_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE visionpipe::sdk ${ARG_LIBRARIES})
  if(ARG_OUTPUT_DIRECTORY)
    set(out_dir "${ARG_OUTPUT_DIRECTORY}")
  elseif(DEFINED VISIONPIPE_PLUGIN_OUTPUT_DIR)
    set(out_dir "${VISIONPIPE_PLUGIN_OUTPUT_DIR}")
  else()
    set(out_dir "${CMAKE_BINARY_DIR}/plugins")
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME "visionpipe-${name}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY "${out_dir}")
  if(DEFINED VISIONPIPE_WARNINGS)
    target_compile_options(${target} PRIVATE ${VISIONPIPE_WARNINGS})
  endif()
  if(NOT DEFINED VISIONPIPE_PLUGIN_INSTALL_DIR)
    set(VISIONPIPE_PLUGIN_INSTALL_DIR lib/visionpipe/plugins)
  endif()
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION "${VISIONPIPE_PLUGIN_INSTALL_DIR}")
    # The plugins a user gets: what the stage reference (docs/CMakeLists.txt) is built from.
    set_property(GLOBAL APPEND PROPERTY VISIONPIPE_INSTALLED_PLUGIN_TARGETS ${target})
  endif()
endfunction()
