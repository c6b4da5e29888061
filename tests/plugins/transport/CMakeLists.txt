# Tests of the transport plugin: the DDS link directly (static library), the stages through the
# harness, and `visionpipe validate` / `visionpipe launch` of pipelines in several processes. DDS
# traffic stays on 127.0.0.1 (share/transport/loopback.xml via CYCLONEDDS_URI) and every test uses
# topics of its own (the process id in the name), so parallel tests never see each other's samples.
if(TARGET visionpipe_transport_lib)
  visionpipe_add_test(plugin_transport_test
    SOURCES transport_test.cpp
    LIBRARIES visionpipe_transport_lib)
  add_dependencies(plugin_transport_test visionpipe_plugin_transport)
  visionpipe_add_test(plugin_transport_launch_test
    SOURCES launch_test.cpp ${PROJECT_SOURCE_DIR}/tests/core/cli/process.cpp
    LIBRARIES nlohmann_json::nlohmann_json
    TIMEOUT 300)
  add_dependencies(plugin_transport_launch_test visionpipe_plugin_transport visionpipe_plugin_sim visionpipe_plugin_io
                   visionpipe_plugin_image visionpipe)
endif()
