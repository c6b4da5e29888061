visionpipe_add_test(plugin_io_test
  SOURCES image_sequence_test.cpp image_pairs_test.cpp video_test.cpp image_writer_test.cpp metrics_writer_test.cpp
          stereo_writers_test.cpp positions_writer_test.cpp
  LIBRARIES opencv_calib3d opencv_imgcodecs opencv_imgproc opencv_videoio nlohmann_json::nlohmann_json)
# The tests load the built plugin through the harness. (Linking videoio here also keeps its large
# dependency tree loaded between harnesses, instead of reloading it for each test.)
add_dependencies(plugin_io_test visionpipe_plugin_io)

# io.labelled_images and io.labelled_image_writer (the detector data sets).
visionpipe_add_test(plugin_io_labelled_test SOURCES labelled_images_test.cpp LIBRARIES opencv_imgcodecs)
add_dependencies(plugin_io_labelled_test visionpipe_plugin_io)

# The recorded-data sources (io.euroc, io.tum_rgbd, io.imu_csv, io.pose_csv, io.stamped_images), timed.
visionpipe_add_test(plugin_io_recorded_test
  SOURCES euroc_test.cpp tum_rgbd_test.cpp imu_csv_test.cpp pose_csv_test.cpp stamped_images_test.cpp
  LIBRARIES opencv_imgcodecs)
add_dependencies(plugin_io_recorded_test visionpipe_plugin_io)

# io.stamped_images in a pipeline through the CLI: two stamped cameras into stereo.rectify.
if(TARGET visionpipe_plugin_stereo)
  visionpipe_add_test(plugin_io_stamped_pipeline_test
    SOURCES stamped_images_pipeline_test.cpp ${PROJECT_SOURCE_DIR}/tests/core/cli/process.cpp
    LIBRARIES nlohmann_json::nlohmann_json)
  add_dependencies(plugin_io_stamped_pipeline_test visionpipe visionpipe_plugin_io visionpipe_plugin_stereo)
else()
  message(STATUS "tests/plugins/io: the stereo plugin is switched off; the stamped-images pipeline test is not built")
endif()
