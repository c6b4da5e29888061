# geometry: triangulators (geometry.triangulate_*), geometry.stereo_calibration, geometry.transform,
# geometry.ceiling_localize, geometry.odometry_fusion, geometry.head_transform, geometry.object_angle, geometry.goal_distance, geometry.chain_link and geometry.relative_position (the calibration and camera file readers are the common library's).
# The maths is a static library so that tests and the benchmark can call it directly.
find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d imgproc)
add_library(visionpipe_geometry_lib STATIC triangulation.cpp planar_fit.cpp head_kinematics.cpp edge_angles.cpp)
target_include_directories(visionpipe_geometry_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(visionpipe_geometry_lib PUBLIC visionpipe::sdk opencv_core PRIVATE opencv_calib3d)
target_compile_options(visionpipe_geometry_lib PRIVATE ${VISIONPIPE_WARNINGS})
set_target_properties(visionpipe_geometry_lib PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)

visionpipe_add_plugin(geometry
  SOURCES triangulate_disparity.cpp triangulate_pixel_offset.cpp triangulate_general.cpp
          stereo_calibration.cpp transform.cpp ceiling_localize.cpp odometry_fusion.cpp head_transform.cpp object_angle.cpp
          goal_distance.cpp chain_link.cpp relative_position.cpp plugin.cpp
  LIBRARIES visionpipe_geometry_lib visionpipe::plugin_common opencv_calib3d opencv_imgproc)
