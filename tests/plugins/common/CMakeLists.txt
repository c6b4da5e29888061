# The plugins' common library (plugins/common) called directly.
visionpipe_add_test(plugin_common_test SOURCES pfm_test.cpp file_naming_test.cpp euroc_calibration_test.cpp
                    calibration_formats_test.cpp LIBRARIES visionpipe::plugin_common opencv_imgcodecs opencv_calib3d)
