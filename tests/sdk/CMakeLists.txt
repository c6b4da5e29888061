# The plugin SDK's header-only helpers (include/visionpipe/).
visionpipe_add_test(sdk_io_test SOURCES io_test.cpp)
visionpipe_add_test(sdk_codec_test SOURCES codec_test.cpp LIBRARIES visionpipe::core opencv_calib3d)
