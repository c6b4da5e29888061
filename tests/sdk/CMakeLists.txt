# The plugin SDK's header-only helpers (include/visionpipe/).
visionpipe_add_test(sdk_io_test SOURCES io_test.cpp)
