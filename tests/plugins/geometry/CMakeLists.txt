find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d imgproc)
visionpipe_add_test(plugin_geometry_test SOURCES triangulation_test.cpp geometry_stages_test.cpp
                    LIBRARIES visionpipe_geometry_lib opencv_calib3d opencv_imgproc nlohmann_json::nlohmann_json)
# The stage tests load the built plugins through the harness.
add_dependencies(plugin_geometry_test visionpipe_plugin_geometry)
