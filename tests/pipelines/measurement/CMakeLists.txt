# pipelines/measurement/*.yaml validate and run (Middlebury on the shared data when present, the
# synthetic pair from sim.scene), and the matchers' working-distance warning (the stereo matcher library's formula).
if(TARGET visionpipe_plugin_sim AND TARGET visionpipe_plugin_stereo AND TARGET visionpipe_plugin_eval)
  find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d imgproc imgcodecs)
  visionpipe_add_test(plugin_measurement_test
    SOURCES measurement_pipelines_test.cpp
    LIBRARIES visionpipe_stereo_matcher_lib opencv_calib3d opencv_imgproc opencv_imgcodecs)
  add_dependencies(plugin_measurement_test visionpipe visionpipe_plugin_sim visionpipe_plugin_stereo
                   visionpipe_plugin_eval visionpipe_plugin_image
                   visionpipe_plugin_io)
  # The harder rendered pair (issue 20): minutes under the sanitizers, so left out there.
  visionpipe_add_test(plugin_measurement_hard_pair_test
    SOURCES measurement_hard_pair_test.cpp
    LIBRARIES visionpipe_stereo_matcher_lib opencv_imgproc opencv_imgcodecs
    LABELS sanitizer_skip)
  add_dependencies(plugin_measurement_hard_pair_test visionpipe visionpipe_plugin_sim visionpipe_plugin_stereo
                   visionpipe_plugin_eval visionpipe_plugin_io)
endif()
