# Parser and validator: every diagnostic kind, extends, --set, parameter decoding.
visionpipe_add_test(core_pipeline_test
  SOURCES pipeline_test.cpp validate_test.cpp decode_param_test.cpp document_test.cpp frames_test.cpp)
# Subgraphs, loaded and run over the test plugin's stages (tests/support).
visionpipe_add_test(core_subgraph_test SOURCES subgraph_test.cpp LIBRARIES visionpipe_test_support)
# Runtime profiles: the profiles block, every profile's settings checked (the test plugin's stages).
visionpipe_add_test(core_profiles_test SOURCES profiles_test.cpp LIBRARIES visionpipe_test_support)
# Pipeline variables (${name}, vars:, --var, the environment), over the test plugin's stages.
visionpipe_add_test(core_variables_test SOURCES variables_test.cpp LIBRARIES visionpipe_test_support)
