visionpipe_add_plugin(util SOURCES passthrough.cpp plugin.cpp)
