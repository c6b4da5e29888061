# The demo pipelines validate and run (through the core API, not the CLI).
visionpipe_add_test(demo_pipelines_test SOURCES demo_pipelines_test.cpp
  LIBRARIES opencv_imgcodecs opencv_videoio nlohmann_json::nlohmann_json)
add_dependencies(demo_pipelines_test visionpipe_plugin_io visionpipe_plugin_image)
