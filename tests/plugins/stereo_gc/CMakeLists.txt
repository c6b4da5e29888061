# stereo.gc through the harness, and its matcher library (energy, max-flow solvers) directly.
visionpipe_add_test(plugin_stereo_gc_test SOURCES gc_test.cpp
                    LIBRARIES visionpipe_stereo_gc_lib opencv_imgcodecs opencv_imgproc)
add_dependencies(plugin_stereo_gc_test visionpipe_plugin_stereo)
