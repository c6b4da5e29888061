# pipelines/measurement/*.yaml validate and run (Middlebury on the shared data when present, the
# synthetic pair from sim.scene), and the matchers' working-distance warning (formula compiled in).
if(TARGET visionpipe_plugin_sim AND TARGET visionpipe_plugin_stereo AND TARGET visionpipe_plugin_eval)
  find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d imgproc imgcodecs)
  visionpipe_add_test(plugin_measurement_test
    SOURCES measurement_pipelines_test.cpp ${PROJECT_SOURCE_DIR}/plugins/stereo/matcher_common.cpp
    LIBRARIES opencv_calib3d opencv_imgproc opencv_imgcodecs)
  target_include_directories(plugin_measurement_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
  add_dependencies(plugin_measurement_test visionpipe visionpipe_plugin_sim visionpipe_plugin_stereo
                   visionpipe_plugin_stereo_io visionpipe_plugin_eval visionpipe_plugin_image
                   visionpipe_plugin_io)
endif()
