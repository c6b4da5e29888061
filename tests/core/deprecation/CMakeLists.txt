# Deprecated stage and parameter names: registration, validation warnings, refused collisions.
visionpipe_add_test(core_deprecation_test SOURCES deprecation_test.cpp)
