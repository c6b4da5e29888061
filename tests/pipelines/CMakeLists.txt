# Scenario suites: the shipped pipelines of one method (pipelines/<method>/) validated and run end
# to end through the CLI or the core API, a folder each. Stage tests live under tests/plugins/.
file(GLOB pipeline_test_subdirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT pipeline_test_subdirs)
foreach(dir IN LISTS pipeline_test_subdirs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
