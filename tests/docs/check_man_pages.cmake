# cmake -DVISIONPIPE_CLI=<binary> -DMAN_DIR=<build>/share/man/man1 -P check_man_pages.cmake
#
# Every sub-command the binary has (`visionpipe complete commands`) has its page
# visionpipe-<command>.1.gz beside visionpipe.1.gz, and no page names a command that is gone.
# Each page renders with `man -l` without a groff warning, names itself in NAME, and documents
# every option of its command (`visionpipe complete options <command>`).
cmake_policy(VERSION 3.25)
foreach(var VISIONPIPE_CLI MAN_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_man_pages.cmake: -D${var}=... is required")
  endif()
endforeach()

# The global options are documented on visionpipe(1); a command's page documents its own.
function(option_names out)
  execute_process(COMMAND "${VISIONPIPE_CLI}" complete options ${ARGN} OUTPUT_VARIABLE options)
  string(REGEX MATCHALL "(^|\n)[^\t\n]+" names "${options}")
  list(TRANSFORM names STRIP)
  set(${out} "${names}" PARENT_SCOPE)
endfunction()
option_names(global_options)

execute_process(COMMAND "${VISIONPIPE_CLI}" complete commands RESULT_VARIABLE rc OUTPUT_VARIABLE commands)
if(NOT rc EQUAL 0 OR commands STREQUAL "")
  message(FATAL_ERROR "`visionpipe complete commands` failed (${rc})")
endif()
string(REGEX REPLACE "\n$" "" commands "${commands}")
string(REPLACE "\n" ";" commands "${commands}")

set(expected_pages visionpipe.1.gz)
foreach(command IN LISTS commands)
  list(APPEND expected_pages visionpipe-${command}.1.gz)
endforeach()
file(GLOB pages RELATIVE "${MAN_DIR}" "${MAN_DIR}/*.1.gz")
set(failures "")
foreach(page IN LISTS expected_pages)
  if(NOT page IN_LIST pages)
    string(APPEND failures "\nno man page ${MAN_DIR}/${page} (add the command to docs/man/CMakeLists.txt)")
  endif()
endforeach()
foreach(page IN LISTS pages)
  if(NOT page IN_LIST expected_pages)
    string(APPEND failures "\n${page}: the binary has no such command")
  endif()
endforeach()

foreach(command "" ${commands})
  if(command STREQUAL "")
    set(page visionpipe)
    set(names "${global_options}")
  else()
    set(page visionpipe-${command})
    option_names(names ${command})
    list(REMOVE_ITEM names ${global_options})
    list(APPEND names -h --help)  # global, but each command's help lists it
  endif()
  if(NOT EXISTS "${MAN_DIR}/${page}.1.gz")
    continue()
  endif()
  # --warnings: groff's warnings on stderr; a fixed width, so the text does not depend on a terminal.
  # ASCII: hyphens stay '-', so the options are found as written.
  execute_process(COMMAND "${CMAKE_COMMAND}" -E env MANWIDTH=100 LC_ALL=C
                          man --warnings -E ascii -l "${MAN_DIR}/${page}.1.gz"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE text ERROR_VARIABLE warnings)
  if(NOT rc EQUAL 0 OR NOT warnings STREQUAL "")
    string(APPEND failures "\n${page}.1.gz: man -l exit ${rc}, warnings:\n${warnings}")
    continue()
  endif()
  # man may hyphenate or break; none of the names below has a hyphen break point in 100 columns.
  if(NOT text MATCHES "NAME\n +${page} +- ")  # justified: the spaces may be doubled
    string(APPEND failures "\n${page}.1.gz: no NAME line '${page} - ...'")
  endif()
  if(NOT command STREQUAL "" AND NOT text MATCHES "visionpipe\\(1\\)")
    string(APPEND failures "\n${page}.1.gz: does not refer to visionpipe(1) for the global options")
  endif()
  foreach(name IN LISTS names)
    # help2man prints options as the help does (-o,--output); a name is followed by no letter.
    if(NOT text MATCHES "${name}([^-a-z]|$)")
      string(APPEND failures "\n${page}.1.gz: option ${name} not documented")
    endif()
  endforeach()
endforeach()
list(LENGTH expected_pages count)
if(failures)
  message(FATAL_ERROR "man pages:${failures}")
endif()
message(STATUS "${count} man pages, each rendering without warnings and documenting its options")
