# Matching metric keys against the names and patterns contracts declare; every plugin's
# declarations well-formed.
visionpipe_add_test(core_metrics_test SOURCES metrics_test.cpp LIBRARIES visionpipe_test_support)
