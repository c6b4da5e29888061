# The plugin SDK's header-only helpers (include/visionpipe/).
visionpipe_add_test(sdk_io_test SOURCES io_test.cpp)
visionpipe_add_test(sdk_codec_test SOURCES codec_test.cpp LIBRARIES visionpipe::core opencv_calib3d)
# The frame tree (frames.hpp): chains, dynamic samples, and every refusal naming its frames.
visionpipe_add_test(sdk_frames_test SOURCES frames_test.cpp)
