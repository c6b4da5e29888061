visionpipe_add_plugin(util SOURCES gate.cpp passthrough.cpp plugin.cpp)
