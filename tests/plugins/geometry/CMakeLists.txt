find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d imgproc)
visionpipe_add_test(plugin_geometry_test SOURCES triangulation_test.cpp geometry_stages_test.cpp transform_test.cpp
                    LIBRARIES visionpipe_geometry_lib opencv_calib3d opencv_imgproc nlohmann_json::nlohmann_json)
# The stage tests load the built plugins through the harness.
add_dependencies(plugin_geometry_test visionpipe_plugin_geometry)

# geometry.ceiling_localize (projected reference points made with calib3d).
visionpipe_add_test(plugin_geometry_ceiling_test SOURCES ceiling_localize_test.cpp LIBRARIES opencv_calib3d)
add_dependencies(plugin_geometry_ceiling_test visionpipe_plugin_geometry)
# geometry.odometry_fusion and its planar fit (the maths library).
visionpipe_add_test(plugin_geometry_fusion_test SOURCES odometry_fusion_test.cpp LIBRARIES visionpipe_geometry_lib)
add_dependencies(plugin_geometry_fusion_test visionpipe_plugin_geometry)

# The pixel-offset method end to end on frames rendered by sim.scene (when the sim plugin is built).
if(TARGET visionpipe_plugin_sim)
  visionpipe_add_test(plugin_geometry_render_test SOURCES pixel_offset_render_test.cpp)
  add_dependencies(plugin_geometry_render_test visionpipe_plugin_sim visionpipe_plugin_detect
                   visionpipe_plugin_geometry)

endif()

# geometry.stereo_calibration, its runtime reconfiguration included (calibration files written by the
# plugins' common library).
visionpipe_add_test(plugin_geometry_calibration_test SOURCES stereo_calibration_test.cpp
                    LIBRARIES visionpipe::plugin_common)
add_dependencies(plugin_geometry_calibration_test visionpipe_plugin_geometry)
# geometry.transform on a dynamic chain (camera -> body static, body -> world from a pose stream at
# another rate, interpolated) in a timed pipeline through the CLI.
if(TARGET visionpipe_plugin_sim AND TARGET visionpipe_plugin_io AND TARGET visionpipe_plugin_eval)
  visionpipe_add_test(plugin_geometry_transform_pipeline_test SOURCES transform_pipeline_test.cpp
                      LIBRARIES nlohmann_json::nlohmann_json)
  add_dependencies(plugin_geometry_transform_pipeline_test visionpipe visionpipe_plugin_sim visionpipe_plugin_io
                   visionpipe_plugin_eval visionpipe_plugin_geometry)
endif()
# geometry.head_transform (the service-robot head's pan/tilt transform).
visionpipe_add_test(plugin_geometry_head_test SOURCES head_transform_test.cpp LIBRARIES visionpipe_geometry_lib)
add_dependencies(plugin_geometry_head_test visionpipe_plugin_geometry)
# geometry.goal_distance (the service robot's coarse -> precise hand-over reading).
visionpipe_add_test(plugin_geometry_goal_test SOURCES goal_distance_test.cpp)
add_dependencies(plugin_geometry_goal_test visionpipe_plugin_geometry)
# geometry.chain_link (a link of the cooperative robots' master -> slave chain).
visionpipe_add_test(plugin_geometry_chain_link_test SOURCES chain_link_test.cpp)
add_dependencies(plugin_geometry_chain_link_test visionpipe_plugin_geometry)
# geometry.object_angle (drawn rectangles, the service-robot scene's plate; its circular mean called directly).
visionpipe_add_test(plugin_geometry_object_angle_test SOURCES object_angle_test.cpp
                    LIBRARIES visionpipe_geometry_lib opencv_imgproc)
add_dependencies(plugin_geometry_object_angle_test visionpipe_plugin_geometry)
if(TARGET visionpipe_plugin_sim)  # the rendered plate
  add_dependencies(plugin_geometry_object_angle_test visionpipe_plugin_sim)
endif()

# geometry.relative_position (the panoramic robot's formation use: one target from another).
visionpipe_add_test(plugin_geometry_relative_position_test SOURCES relative_position_test.cpp)
add_dependencies(plugin_geometry_relative_position_test visionpipe_plugin_geometry)
