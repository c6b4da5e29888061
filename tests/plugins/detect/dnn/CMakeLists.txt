# detect.dnn on tiny networks the test writes itself: Darknet cfg + weights (C++) and ONNX
# (make_tiny_onnx.py, run with the system python3 and python3-onnx, which .ci/setup installs; the
# test fails, rather than skips, when they are missing).
find_program(VISIONPIPE_DNN_TEST_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT VISIONPIPE_DNN_TEST_PYTHON3)
  set(VISIONPIPE_DNN_TEST_PYTHON3 /usr/bin/python3)
endif()
visionpipe_add_test(plugin_detect_dnn_test SOURCES detect_dnn_test.cpp LIBRARIES opencv_imgproc)
target_compile_definitions(plugin_detect_dnn_test PRIVATE VISIONPIPE_PYTHON3="${VISIONPIPE_DNN_TEST_PYTHON3}")
add_dependencies(plugin_detect_dnn_test visionpipe_plugin_detect)

