# Executor semantics (the test plugin from tests/support, the util plugin) and its timing helper.
visionpipe_add_test(executor_test SOURCES executor_test.cpp
                    LIBRARIES visionpipe_test_support nlohmann_json::nlohmann_json)
visionpipe_add_test(executor_timing_test SOURCES timing_test.cpp)
# White-box: the histogram is internal to the core.
target_include_directories(executor_timing_test PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
# Streams in time: timed sources, input policies, port arrays, bounded queues (stages of its own).
visionpipe_add_test(streams_test SOURCES streams_test.cpp LIBRARIES visionpipe_test_support)
# Runtime profiles in a run: switch frames, hysteresis, thread counts (the test plugin's stages).
visionpipe_add_test(core_profiles_run_test SOURCES profiles_test.cpp
                    LIBRARIES visionpipe_test_support nlohmann_json::nlohmann_json)
