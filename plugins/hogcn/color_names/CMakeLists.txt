# Colour Names lookup table (see color_names_table.hpp and share/colornames/README.md).
#   visionpipe_color_names              the table: loader of the published text forms + the project's
#                                       derived table embedded in the binary (static, PIC, hidden
#                                       visibility: linked into the hogcn plugin and tests).
#   visionpipe_color_names_derivation   how the derived table is made from the X11 colour names.
#   visionpipe_derive_color_names       the program that writes share/colornames/derived_w2c.csv.
set(VISIONPIPE_DERIVED_COLOR_NAMES_CSV "${PROJECT_SOURCE_DIR}/share/colornames/derived_w2c.csv")
if(NOT EXISTS "${VISIONPIPE_DERIVED_COLOR_NAMES_CSV}")
  message(FATAL_ERROR "the derived Colour Names table ${VISIONPIPE_DERIVED_COLOR_NAMES_CSV} is missing")
endif()

add_library(visionpipe_color_names STATIC color_names_table.cpp)
target_include_directories(visionpipe_color_names PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visionpipe_color_names PUBLIC visionpipe::sdk)
target_compile_options(visionpipe_color_names PRIVATE ${VISIONPIPE_WARNINGS})
target_compile_definitions(visionpipe_color_names PRIVATE
  VISIONPIPE_DERIVED_COLOR_NAMES_CSV="${VISIONPIPE_DERIVED_COLOR_NAMES_CSV}")
# .incbin is invisible to the dependency scanner: rebuild when the table changes.
set_source_files_properties(color_names_table.cpp PROPERTIES OBJECT_DEPENDS "${VISIONPIPE_DERIVED_COLOR_NAMES_CSV}")
set_target_properties(visionpipe_color_names PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

add_library(visionpipe_color_names_derivation STATIC derive_color_names.cpp)
target_link_libraries(visionpipe_color_names_derivation PUBLIC visionpipe_color_names)
target_compile_options(visionpipe_color_names_derivation PRIVATE ${VISIONPIPE_WARNINGS})
set_target_properties(visionpipe_color_names_derivation PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

add_executable(visionpipe_derive_color_names derive_color_names_main.cpp)
target_link_libraries(visionpipe_derive_color_names PRIVATE visionpipe_color_names_derivation)
target_compile_options(visionpipe_derive_color_names PRIVATE ${VISIONPIPE_WARNINGS})
