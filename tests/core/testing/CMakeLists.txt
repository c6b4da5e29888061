# The one-stage harness, driving util.passthrough and the test plugin's stages.
visionpipe_add_test(harness_test SOURCES harness_test.cpp LIBRARIES visionpipe_test_support)
