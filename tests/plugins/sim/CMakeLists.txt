# Tests of the sim plugin: the renderer classes directly (static library) and the stages through the
# harness and the CLI.
if(TARGET visionpipe_sim_lib)
  find_package(OpenCV 4 REQUIRED COMPONENTS calib3d)
  visionpipe_add_test(plugin_sim_test
    SOURCES camera_model_test.cpp scene_loader_test.cpp render_test.cpp scenario_test.cpp stage_test.cpp imu_test.cpp
            pipeline_test.cpp water_test.cpp
    LIBRARIES visionpipe_sim_lib visionpipe::plugin_common opencv_calib3d opencv_imgcodecs nlohmann_json::nlohmann_json)
  add_dependencies(plugin_sim_test visionpipe_plugin_sim visionpipe)
endif()

# sim.detection_samples: the generator directly and the stage through the harness.
if(TARGET visionpipe_detection_samples_lib)
  visionpipe_add_test(plugin_sim_detection_samples_test
    SOURCES detection_samples_test.cpp detection_pipeline_test.cpp
    LIBRARIES visionpipe_detection_samples_lib opencv_imgproc)
  add_dependencies(plugin_sim_detection_samples_test visionpipe_plugin_sim visionpipe_plugin_io visionpipe)
endif()

# sim.signal through the harness.
if(TARGET visionpipe_plugin_sim)
  visionpipe_add_test(plugin_sim_signal_test SOURCES signal_test.cpp)
  add_dependencies(plugin_sim_signal_test visionpipe_plugin_sim)
  visionpipe_add_test(plugin_sim_odometry_test SOURCES odometry_test.cpp)
  add_dependencies(plugin_sim_odometry_test visionpipe_plugin_sim)
endif()
