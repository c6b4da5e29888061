# Stage tests of the stereo plugin (loaded through the harness). The common library's calibration
# file writer makes calibration files for stereo.rectify.
visionpipe_add_test(plugin_stereo_test
  SOURCES stereo_test.cpp
  LIBRARIES visionpipe::plugin_common opencv_calib3d opencv_features2d opencv_imgcodecs opencv_imgproc opencv_ximgproc)
add_dependencies(plugin_stereo_test visionpipe_plugin_stereo)

# stereo.ncc (brute-force reference, thread independence, Middlebury bounds).
visionpipe_add_test(plugin_stereo_ncc_test
  SOURCES ncc_test.cpp
  LIBRARIES opencv_core opencv_imgcodecs opencv_imgproc)
add_dependencies(plugin_stereo_ncc_test visionpipe_plugin_stereo)

# stereo.gc and its matcher library.
add_subdirectory(gc)

# stereo.rectify and stereo.rectify_detections on a fisheye (equidistant) pair.
visionpipe_add_test(plugin_stereo_fisheye_rectify_test
  SOURCES fisheye_rectify_test.cpp
  LIBRARIES visionpipe::plugin_common opencv_core opencv_calib3d opencv_imgproc)
add_dependencies(plugin_stereo_fisheye_rectify_test visionpipe_plugin_stereo)

# stereo.rectify_detections (boxes into the rectified image; the panoramic pair's flat-port calibration).
visionpipe_add_test(plugin_stereo_rectify_detections_test
  SOURCES rectify_detections_test.cpp
  LIBRARIES visionpipe::plugin_common opencv_core opencv_calib3d)
add_dependencies(plugin_stereo_rectify_detections_test visionpipe_plugin_stereo)

# stereo.sgm (synthetic planes, radiometric robustness, threads, Middlebury bounds) and the
# census transform of the shared data terms.
visionpipe_add_test(plugin_stereo_sgm_test
  SOURCES sgm_test.cpp
  LIBRARIES visionpipe_stereo_data_terms_lib opencv_core opencv_imgcodecs opencv_imgproc)
add_dependencies(plugin_stereo_sgm_test visionpipe_plugin_stereo)

# stereo.support_points (synthetic planes, a textureless pair, the triangulated prior, Middlebury
# bounds) and stereo.sgm's prior input.
visionpipe_add_test(plugin_stereo_support_points_test
  SOURCES support_points_test.cpp
  LIBRARIES visionpipe_stereo_sgm_lib opencv_core opencv_imgcodecs opencv_imgproc)
add_dependencies(plugin_stereo_support_points_test visionpipe_plugin_stereo)

# stereo.lr_check and stereo.remove_small_segments (against cv::filterSpeckles).
visionpipe_add_test(plugin_stereo_disparity_filters_test
  SOURCES disparity_filters_test.cpp
  LIBRARIES opencv_core opencv_calib3d opencv_imgproc)
add_dependencies(plugin_stereo_disparity_filters_test visionpipe_plugin_stereo)

# The gradient term of the shared data terms in stereo.sgm and stereo.gc (the formula, weight 0,
# threads, bad parameters, Middlebury bounds).
visionpipe_add_test(plugin_stereo_gradient_term_test
  SOURCES gradient_term_test.cpp
  LIBRARIES visionpipe_stereo_data_terms_lib opencv_core opencv_imgcodecs opencv_imgproc)
add_dependencies(plugin_stereo_gradient_term_test visionpipe_plugin_stereo)
