# include()d by the cmake -P test scripts (install_test.cmake, package_test.cmake).
#
# run(<step> <command> [args...]): runs the command; on a non-zero exit fails the script with the
# step's name, the command and its output; else prints "<step>: ok", so a log shows how far the
# script got. The output (stdout and stderr) is left in last_output.
function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step} failed (${rc}):\n  ${ARGN}\n${out}")
  endif()
  message(STATUS "${step}: ok")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()
