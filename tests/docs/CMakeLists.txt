# The man pages (docs/man): one per sub-command the binary has, each rendering cleanly.
get_property(man_dir GLOBAL PROPERTY VISIONPIPE_MAN_DIR)
add_test(NAME man_pages_cover_every_command
         COMMAND ${CMAKE_COMMAND} -DVISIONPIPE_CLI=$<TARGET_FILE:visionpipe> -DMAN_DIR=${man_dir}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_man_pages.cmake)

# docs/stages.md is current: printed again from the built plugins, it equals the committed file.
get_property(switched_off GLOBAL PROPERTY VISIONPIPE_FAMILIES_SWITCHED_OFF)
get_property(stage_docs_file GLOBAL PROPERTY VISIONPIPE_STAGE_DOCS_FILE)
if(switched_off)
  message(STATUS "tests/docs: plugin families switched off (${switched_off}); docs/stages.md is not checked")
  return()
endif()
add_test(NAME docs_stages_md_is_current
         COMMAND ${CMAKE_COMMAND}
                 -DVISIONPIPE_CLI=$<TARGET_FILE:visionpipe>
                 -DCOMMITTED=${stage_docs_file}
                 -DFRESH=${PROJECT_BINARY_DIR}/tests/docs-scratch/stages.md
                 -DBINARY_DIR=${PROJECT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_stage_docs.cmake)
