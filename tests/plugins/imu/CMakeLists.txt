visionpipe_add_test(plugin_imu_test SOURCES attitude_test.cpp attitude_euroc_test.cpp)
# The tests load the built imu plugin through the harness.
add_dependencies(plugin_imu_test visionpipe_plugin_imu)
