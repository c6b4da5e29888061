# stereo.gc's matcher on tsukuba (full and 320x240), both max-flow solvers, with and without its band, against OpenCV's SGBM
# and BM called directly (gc_bench.cpp).
add_executable(visionpipe_gc_bench ${CMAKE_CURRENT_LIST_DIR}/gc_bench.cpp)
target_link_libraries(visionpipe_gc_bench PRIVATE visionpipe_stereo_gc_lib visionpipe_stereo_sgm_lib benchmark::benchmark
                      opencv_calib3d opencv_imgcodecs opencv_imgproc)
target_compile_options(visionpipe_gc_bench PRIVATE ${VISIONPIPE_WARNINGS})
target_compile_definitions(visionpipe_gc_bench PRIVATE VISIONPIPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
