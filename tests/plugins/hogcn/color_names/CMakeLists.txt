# Tests of the Colour Names table (plugins/hogcn/color_names). The hogcn plugin's CMakeLists adds the
# library; plugins/ is configured before tests/, so add it here only when that has not happened
# (hogcn's folder absent or switched off).
if(NOT TARGET visionpipe_color_names)
  add_subdirectory(${PROJECT_SOURCE_DIR}/plugins/hogcn/color_names ${CMAKE_CURRENT_BINARY_DIR}/color_names)
endif()
visionpipe_add_test(plugin_hogcn_color_names_test SOURCES color_names_table_test.cpp
                    LIBRARIES visionpipe_color_names_derivation Threads::Threads)
