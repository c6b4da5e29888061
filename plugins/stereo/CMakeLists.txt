# The rectify stage reads calibration files with the calib plugin's reader, compiled in here too
# (plugins are separate modules and do not link each other).
visionpipe_add_plugin(stereo
  SOURCES rectify.cpp matcher_common.cpp bm.cpp sgbm.cpp wls_filter.cpp plugin.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/../calib/calibration_file.cpp
  LIBRARIES opencv_calib3d opencv_imgproc opencv_ximgproc)
