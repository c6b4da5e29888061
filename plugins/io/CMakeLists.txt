# io: sources and sinks. The stereo writers (io.disparity_writer, io.points_writer) and
# io.positions_writer live here with the other io.* stages; their shared code (PFM, colour map,
# file naming) is the common library's. The recorded-data sources (io.euroc, io.tum_rgbd,
# io.imu_csv, io.pose_csv, io.stamped_images) share text_table and imu_table.
visionpipe_add_plugin(io
  SOURCES common.cpp image_sequence.cpp image_pairs.cpp video.cpp image_writer.cpp metrics_writer.cpp plugin.cpp
          labelled_images.cpp labelled_image_writer.cpp disparity_writer.cpp points_writer.cpp positions_writer.cpp
          text_table.cpp imu_table.cpp euroc.cpp tum_rgbd.cpp tum_rgbd_writer.cpp imu_csv.cpp pose_csv.cpp stamped_images.cpp
  LIBRARIES visionpipe::plugin_common opencv_imgcodecs opencv_imgproc opencv_videoio nlohmann_json::nlohmann_json)
