visionpipe_add_plugin(stereo_io
  SOURCES file_naming.cpp disparity_writer.cpp points_writer.cpp plugin.cpp
  LIBRARIES opencv_imgcodecs opencv_imgproc)
# "stereo/stereo_geometry.hpp", "stereo/pfm.hpp": headers shared with the stereo plugin.
target_include_directories(visionpipe_plugin_stereo_io PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
