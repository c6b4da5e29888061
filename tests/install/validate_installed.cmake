# cmake -DBINARY_DIR=<build> -DPREFIX=<scratch prefix> -P validate_installed.cmake
#
# Installs the build into PREFIX and validates every installed pipeline with the installed
# binary. Pipelines that name the external data (${data}, outside the install) are checked against
# VISIONPIPE_DATA when it is set; those, without it, and the ones naming the network that is not
# shipped (share/models) are validated with --no-file-checks, and listed
# as such; every other one must find all its input files. One synthetic pipeline is also run for
# a frame, which needs its scene to be really there.
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BINARY_DIR}" --prefix "${PREFIX}"
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc}): ${err}")
endif()
set(vp "${PREFIX}/bin/visionpipe")
file(GLOB_RECURSE files "${PREFIX}/share/visionpipe/pipelines/*.yaml")
list(SORT files)
set(failures "")
set(checked_files "")
set(unchecked "")
foreach(file IN LISTS files)
  file(READ "${file}" text)
  # OpenCV calibration files sit beside the pipelines; a pipeline has nodes or extends another.
  # A subgraph file (top-level `subgraph:`) is validated through the pipelines that use it.
  if(NOT text MATCHES "(^|\n)(nodes|extends):" OR text MATCHES "(^|\n)subgraph:")
    continue()
  endif()
  # What the pipeline names includes what the files it extends name.
  set(all_text "${text}")
  set(current "${file}")
  set(current_text "${text}")
  foreach(level RANGE 8)
    if(NOT current_text MATCHES "(^|\n)extends: *([^\n#]+)")
      break()
    endif()
    string(STRIP "${CMAKE_MATCH_2}" base)
    get_filename_component(folder "${current}" DIRECTORY)
    set(current "${folder}/${base}")
    if(NOT EXISTS "${current}")
      break()
    endif()
    file(READ "${current}" current_text)
    string(APPEND all_text "${current_text}")
  endforeach()
  # ${data} is found from VISIONPIPE_DATA, as a user's installed copy would find it.
  if(all_text MATCHES "share/models" OR (all_text MATCHES "\\$\\{data\\}" AND NOT IS_DIRECTORY "$ENV{VISIONPIPE_DATA}"))
    list(APPEND unchecked "${file}")
  else()
    list(APPEND checked_files "${file}")
  endif()
endforeach()
list(LENGTH checked_files checked)

# One `validate` per group (each file is validated on its own; the JSON says which passed), since
# every process loads every plugin.
function(validate_group group_files extra_args)
  if(NOT group_files)
    return()
  endif()
  execute_process(COMMAND "${vp}" validate ${group_files} ${extra_args} --format json
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(JSON kind ERROR_VARIABLE json_error TYPE "${out}")
  if(json_error)
    set(failures "${failures}\nvalidate wrote no JSON (exit ${rc}): ${err}" PARENT_SCOPE)
    return()
  endif()
  list(LENGTH group_files count)
  if(count EQUAL 1)
    set(reports "${out}")
  else()
    string(JSON reports GET "${out}" pipelines)
  endif()
  set(found "")
  math(EXPR last "${count} - 1")
  foreach(index RANGE ${last})
    if(count EQUAL 1)
      set(report "${reports}")
    else()
      string(JSON report GET "${reports}" ${index})
    endif()
    string(JSON file GET "${report}" file)
    string(JSON ok GET "${report}" ok)
    if(NOT ok)
      string(JSON diagnostics GET "${report}" diagnostics)
      set(found "${found}\n${file}:\n${diagnostics}")
    endif()
  endforeach()
  set(failures "${failures}${found}" PARENT_SCOPE)
endfunction()
validate_group("${checked_files}" "")
validate_group("${unchecked}" "--no-file-checks")

string(REPLACE ";" "\n  " unchecked_text "${unchecked}")
message(STATUS "validated with file checks: ${checked}; without (external data or models):\n  ${unchecked_text}")
if(checked LESS 5)
  message(FATAL_ERROR "only ${checked} installed pipelines were validated with file checks")
endif()
if(failures)
  message(FATAL_ERROR "installed pipelines that do not validate:${failures}")
endif()

# The scene must be readable, not only present: one frame of the static-target dataset.
set(run_dir "${PREFIX}/../run")
file(REMOVE_RECURSE "${run_dir}")
execute_process(COMMAND "${vp}" run "${PREFIX}/share/visionpipe/pipelines/sim/static_target_dataset.yaml"
                        --frames 1 --output "${run_dir}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed static_target_dataset.yaml does not run:\n${out}${err}")
endif()
