# common/ is the internal library the plugins share (not a family, always built); then one folder
# per stage family, each can be switched off with -DVISIONPIPE_PLUGIN_<FAMILY>=OFF.
add_subdirectory(common)
file(GLOB families LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT families)
foreach(family IN LISTS families)
  if(NOT family STREQUAL "common" AND IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${family} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    string(TOUPPER ${family} FAMILY)
    option(VISIONPIPE_PLUGIN_${FAMILY} "Build the ${family} plugin" ON)
    if(VISIONPIPE_PLUGIN_${FAMILY})
      add_subdirectory(${family})
    endif()
  endif()
endforeach()
