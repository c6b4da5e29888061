# The data terms (Birchfield-Tomasi, census) the matchers stereo.gc and stereo.sgm share.
add_library(visionpipe_stereo_data_terms_lib STATIC data_terms.cpp)
target_include_directories(visionpipe_stereo_data_terms_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visionpipe_stereo_data_terms_lib PUBLIC opencv_core PRIVATE visionpipe::sdk opencv_imgproc)
target_compile_options(visionpipe_stereo_data_terms_lib PRIVATE ${VISIONPIPE_WARNINGS})
set_target_properties(visionpipe_stereo_data_terms_lib PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

# The graph-cut matcher's energy, α-expansion and max-flow solvers are a static library so that
# tests and the benchmark can call them directly (energy per move, solver comparison).
add_library(visionpipe_stereo_gc_lib STATIC gc_matcher.cpp gc_maxflow.cpp)
target_include_directories(visionpipe_stereo_gc_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visionpipe_stereo_gc_lib PUBLIC opencv_core visionpipe_stereo_data_terms_lib PRIVATE visionpipe::sdk Boost::headers)
target_compile_options(visionpipe_stereo_gc_lib PRIVATE ${VISIONPIPE_WARNINGS})
set_target_properties(visionpipe_stereo_gc_lib PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

# The semi-global matcher of stereo.sgm and the support points / prior of stereo.support_points, a
# library for the tests and the benchmark.
add_library(visionpipe_stereo_sgm_lib STATIC sgm_matcher.cpp support_matcher.cpp)
target_include_directories(visionpipe_stereo_sgm_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visionpipe_stereo_sgm_lib PUBLIC opencv_core visionpipe_stereo_data_terms_lib
                      PRIVATE visionpipe::sdk opencv_imgproc)
target_compile_options(visionpipe_stereo_sgm_lib PRIVATE ${VISIONPIPE_WARNINGS})
set_target_properties(visionpipe_stereo_sgm_lib PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

# What the matchers share (input preparation, ROI, the working-distance arithmetic) is a static
# library too, so that tests call the formulas without compiling plugin sources.
add_library(visionpipe_stereo_matcher_lib STATIC matcher_common.cpp)
target_include_directories(visionpipe_stereo_matcher_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visionpipe_stereo_matcher_lib PUBLIC visionpipe::sdk opencv_core opencv_calib3d
                      PRIVATE opencv_imgproc opencv_ximgproc)
target_compile_options(visionpipe_stereo_matcher_lib PRIVATE ${VISIONPIPE_WARNINGS})
set_target_properties(visionpipe_stereo_matcher_lib PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

visionpipe_add_plugin(stereo
  SOURCES rectify.cpp rectify_detections.cpp bm.cpp sgbm.cpp sgm.cpp support_points.cpp disparity_filters.cpp wls_filter.cpp gc.cpp ncc.cpp plugin.cpp
  LIBRARIES visionpipe_stereo_gc_lib visionpipe_stereo_sgm_lib visionpipe_stereo_matcher_lib visionpipe::plugin_common
            opencv_calib3d opencv_imgproc opencv_ximgproc)
