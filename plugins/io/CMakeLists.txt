visionpipe_add_plugin(io
  SOURCES common.cpp image_sequence.cpp image_pairs.cpp video.cpp image_writer.cpp metrics_writer.cpp plugin.cpp
          labelled_images.cpp labelled_image_writer.cpp
  LIBRARIES opencv_imgcodecs opencv_imgproc opencv_videoio nlohmann_json::nlohmann_json)
