# cmake -DVISIONPIPE_CLI=<binary> -DSUB_COMMAND=<sub-command, empty: the main page>
#       -DALL_COMMANDS=<sub-commands> -DVERSION=<x.y.z> -DHELP2MAN=<help2man> -DGZIP=<gzip>
#       -DINCLUDE=<visionpipe.h2m> -DWORK_DIR=<scratch> -DOUTPUT=<page.1.gz> -P man_page.cmake
#
# One man page from `visionpipe [COMMAND] --help` by help2man. help2man runs a program, so a
# sub-command's page is made from a two-line script named visionpipe-COMMAND that calls
# `visionpipe COMMAND`. The NAME line is the help's first line (the command's description); the
# version string "PAGE (visionpipe) X.Y.Z" is where help2man takes the page's name from.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
if(SUB_COMMAND STREQUAL "")
  set(page "visionpipe")
  set(program "${VISIONPIPE_CLI}")
else()
  set(page "visionpipe-${SUB_COMMAND}")
  set(program "${WORK_DIR}/${page}")
  file(WRITE "${program}" "#!/bin/sh\nexec \"${VISIONPIPE_CLI}\" ${SUB_COMMAND} \"$@\"\n")
  file(CHMOD "${program}" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                                      WORLD_READ WORLD_EXECUTE)
endif()

execute_process(COMMAND "${program}" --help RESULT_VARIABLE rc OUTPUT_VARIABLE help ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${page} --help failed (${rc}): ${err}")
endif()
string(REGEX MATCH "^[^\n]*" name "${help}")
if(SUB_COMMAND STREQUAL "")
  # "visionpipe: vision pipelines ..." -> "vision pipelines ..."
  string(REGEX REPLACE "^visionpipe: *" "" name "${name}")
endif()

# SEE ALSO: the main page lists every sub-command's; a sub-command's names the main page.
set(include_file "${WORK_DIR}/${page}.h2m")
file(READ "${INCLUDE}" common)
if(SUB_COMMAND STREQUAL "")
  set(see_also "")
  foreach(other IN LISTS ALL_COMMANDS)
    list(APPEND see_also "\\fBvisionpipe-${other}\\fR(1)")
  endforeach()
  list(JOIN see_also ",\n" see_also)
else()
  set(see_also "\\fBvisionpipe\\fR(1)")
endif()
if(NOT SUB_COMMAND STREQUAL "")
  string(PREPEND common "[GLOBAL OPTIONS]\nThe options of \\fBvisionpipe\\fR(1) are accepted after the "
                        "command name too.\n\n")
endif()
file(WRITE "${include_file}" "${common}\n[SEE ALSO]\n${see_also}\n")

execute_process(COMMAND "${HELP2MAN}" --no-info --section=1 "--name=${name}"
                        "--version-string=${page} (visionpipe) ${VERSION}" "--include=${include_file}"
                        "--output=${WORK_DIR}/${page}.1" "${program}"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "help2man ${page} failed (${rc}): ${err}")
endif()
# -n: no name or time stamp in the .gz, so an unchanged page is byte-identical.
execute_process(COMMAND "${GZIP}" -9n -c "${WORK_DIR}/${page}.1" OUTPUT_FILE "${OUTPUT}.tmp" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gzip ${page}.1 failed (${rc})")
endif()
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
