# Prints the stage reference from the built plugins into FRESH and compares it with the committed
# COMMITTED (docs/stages.md); a difference fails, showing it and the command that regenerates.
#   cmake -DVISIONPIPE_CLI=... -DCOMMITTED=... -DFRESH=... -DBINARY_DIR=... -P check_stage_docs.cmake
file(REMOVE "${FRESH}")
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env --unset=VISIONPIPE_PLUGIN_PATH
          "${VISIONPIPE_CLI}" describe --all --format markdown -o "${FRESH}"
  RESULT_VARIABLE status
  ERROR_VARIABLE errors)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "`visionpipe describe --all --format markdown` failed (exit ${status}):\n${errors}")
endif()

set(regenerate "cmake --build ${BINARY_DIR} --target stage-docs")
if(NOT EXISTS "${COMMITTED}")
  message(FATAL_ERROR "${COMMITTED} is missing. Write it with\n  ${regenerate}\nand commit it.")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${COMMITTED}" "${FRESH}" RESULT_VARIABLE differs)
if(differs)
  find_program(DIFF_PROGRAM diff)
  set(shown "")
  if(DIFF_PROGRAM)
    execute_process(COMMAND "${DIFF_PROGRAM}" -u "${COMMITTED}" "${FRESH}" OUTPUT_VARIABLE shown)
  endif()
  message(FATAL_ERROR "${shown}\n${COMMITTED} is stale: the plugins' contracts print another "
                      "reference (${FRESH}). Regenerate it with\n  ${regenerate}\nand commit it.")
endif()
message(STATUS "${COMMITTED} is current")
