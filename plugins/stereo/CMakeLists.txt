# The graph-cut matcher's energy, α-expansion and max-flow solvers are a static library so that
# tests and the benchmark can call them directly (energy per move, solver comparison).
add_library(visionpipe_stereo_gc_lib STATIC gc_matcher.cpp gc_maxflow.cpp)
target_include_directories(visionpipe_stereo_gc_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visionpipe_stereo_gc_lib PUBLIC opencv_core PRIVATE visionpipe::sdk Boost::headers)
target_compile_options(visionpipe_stereo_gc_lib PRIVATE ${VISIONPIPE_WARNINGS})
set_target_properties(visionpipe_stereo_gc_lib PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

# The rectify stage reads calibration files with the calib plugin's reader, compiled in here too
# (plugins are separate modules and do not link each other).
visionpipe_add_plugin(stereo
  SOURCES rectify.cpp matcher_common.cpp bm.cpp sgbm.cpp wls_filter.cpp gc.cpp plugin.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/../calib/calibration_file.cpp
  LIBRARIES visionpipe_stereo_gc_lib opencv_calib3d opencv_imgproc opencv_ximgproc)
