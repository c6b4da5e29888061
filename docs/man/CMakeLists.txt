# Man pages printed from the CLI's --help by Debian's help2man at build time: visionpipe(1) and one
# page per sub-command, visionpipe-<command>(1), gzipped (as Debian installs them) into
# <build>/share/man/man1 and installed to share/man/man1. tests/docs checks that every sub-command
# the binary has (`visionpipe complete commands`) has its page and that each renders cleanly.
find_program(VISIONPIPE_HELP2MAN help2man)
find_program(VISIONPIPE_GZIP gzip)
if(NOT VISIONPIPE_HELP2MAN OR NOT VISIONPIPE_GZIP)
  message(FATAL_ERROR "docs/man: help2man and gzip are needed for the man pages "
                      "(apt-get install help2man gzip; .ci/setup installs them)")
endif()

# The sub-commands; a new one without a page fails the test man_pages_cover_every_command.
set(VISIONPIPE_CLI_COMMANDS validate run compare sweep launch plugins describe graph schema data)
set(man_dir "${PROJECT_BINARY_DIR}/share/man/man1")
set(pages "")
foreach(command "" ${VISIONPIPE_CLI_COMMANDS})
  if(command STREQUAL "")
    set(page "visionpipe")
  else()
    set(page "visionpipe-${command}")
  endif()
  add_custom_command(
    OUTPUT "${man_dir}/${page}.1.gz"
    COMMAND ${CMAKE_COMMAND} -DVISIONPIPE_CLI=$<TARGET_FILE:visionpipe> "-DSUB_COMMAND=${command}"
            "-DALL_COMMANDS=${VISIONPIPE_CLI_COMMANDS}" -DVERSION=${PROJECT_VERSION}
            -DHELP2MAN=${VISIONPIPE_HELP2MAN} -DGZIP=${VISIONPIPE_GZIP}
            -DINCLUDE=${CMAKE_CURRENT_SOURCE_DIR}/visionpipe.h2m
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${page}
            "-DOUTPUT=${man_dir}/${page}.1.gz"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/man_page.cmake
    DEPENDS visionpipe ${CMAKE_CURRENT_SOURCE_DIR}/man_page.cmake ${CMAKE_CURRENT_SOURCE_DIR}/visionpipe.h2m
    COMMENT "Man page ${page}(1)"
    VERBATIM)
  list(APPEND pages "${man_dir}/${page}.1.gz")
endforeach()
add_custom_target(man-pages ALL DEPENDS ${pages})
install(FILES ${pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
set_property(GLOBAL PROPERTY VISIONPIPE_MAN_DIR "${man_dir}")
