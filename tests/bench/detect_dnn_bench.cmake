# detect.dnn against OpenCV DNN called directly on a YOLOv3-tiny-shaped network whose weights the
# benchmark writes, and the shipped panoramic network share/models/panoramic-robot-net.onnx
# (detect_dnn_bench.cpp). The stage comes from the detect library.
add_executable(visionpipe_detect_dnn_bench ${CMAKE_CURRENT_LIST_DIR}/detect_dnn_bench.cpp)
target_include_directories(visionpipe_detect_dnn_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/plugins/detect/dnn)
target_link_libraries(visionpipe_detect_dnn_bench PRIVATE visionpipe_detect_lib benchmark::benchmark opencv_dnn
                      opencv_imgproc)
target_compile_options(visionpipe_detect_dnn_bench PRIVATE ${VISIONPIPE_WARNINGS})
target_compile_definitions(visionpipe_detect_dnn_bench PRIVATE VISIONPIPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
