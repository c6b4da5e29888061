# Tests of the stage plugins, one folder per family (each with its own CMakeLists.txt).
file(GLOB plugin_test_subdirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT plugin_test_subdirs)
foreach(dir IN LISTS plugin_test_subdirs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
