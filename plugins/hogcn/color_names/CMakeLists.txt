# visionpipe_color_names: the Colour Names lookup table (loader of the published forms + the
# project's derived table embedded in the binary). Static, PIC, hidden visibility: it is linked into
# the hogcn plugin and into tests.
add_library(visionpipe_color_names STATIC color_names_table.cpp)
target_include_directories(visionpipe_color_names PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visionpipe_color_names PUBLIC visionpipe::sdk)
target_compile_options(visionpipe_color_names PRIVATE ${VISIONPIPE_WARNINGS})
set_target_properties(visionpipe_color_names PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)
