# fusion.multi_view through the one-stage harness.
visionpipe_add_test(plugin_fusion_test SOURCES multi_view_test.cpp)
add_dependencies(plugin_fusion_test visionpipe_plugin_fusion)
