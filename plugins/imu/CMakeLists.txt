visionpipe_add_plugin(imu SOURCES attitude.cpp plugin.cpp)
