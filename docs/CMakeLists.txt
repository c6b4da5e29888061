# docs/stages.md, the stage reference, is printed from the plugins' contracts by
# `visionpipe describe --all --format markdown`. After a stage's ports, parameters or metrics
# change, write it again with
#   cmake --build build --target stage-docs
# and commit it; the test docs_stages_md_is_current (tests/docs) fails while it is stale.
#
# Only a build with every plugin family switched on prints the whole reference: otherwise the
# target refuses, rather than write a reference with families missing.
add_subdirectory(man)

set(stage_docs_file "${CMAKE_CURRENT_SOURCE_DIR}/stages.md")
set(switched_off "")
file(GLOB family_lists RELATIVE "${PROJECT_SOURCE_DIR}/plugins" "${PROJECT_SOURCE_DIR}/plugins/*/CMakeLists.txt")
foreach(family_list IN LISTS family_lists)
  get_filename_component(family "${family_list}" DIRECTORY)
  if(family STREQUAL "common")  # the plugins' shared library, not a family: always built
    continue()
  endif()
  string(TOUPPER "${family}" FAMILY)
  if(NOT VISIONPIPE_PLUGIN_${FAMILY})
    list(APPEND switched_off "${family}")
  endif()
endforeach()
# Read by tests/docs.
set_property(GLOBAL PROPERTY VISIONPIPE_FAMILIES_SWITCHED_OFF "${switched_off}")
set_property(GLOBAL PROPERTY VISIONPIPE_STAGE_DOCS_FILE "${stage_docs_file}")

if(switched_off)
  add_custom_target(stage-docs
    COMMAND ${CMAKE_COMMAND} -E echo "stage-docs: plugin families switched off (${switched_off}); docs/stages.md not written"
    COMMAND ${CMAKE_COMMAND} -E false
    VERBATIM)
  return()
endif()

get_property(plugin_targets GLOBAL PROPERTY VISIONPIPE_INSTALLED_PLUGIN_TARGETS)
# VISIONPIPE_PLUGIN_PATH unset: the reference lists the plugins of this tree, not the caller's own.
add_custom_target(stage-docs
  COMMAND ${CMAKE_COMMAND} -E env --unset=VISIONPIPE_PLUGIN_PATH
          $<TARGET_FILE:visionpipe> describe --all --format markdown -o "${stage_docs_file}"
  COMMENT "Writing docs/stages.md from the plugins' contracts"
  VERBATIM)
add_dependencies(stage-docs visionpipe ${plugin_targets})
