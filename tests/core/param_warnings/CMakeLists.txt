# The SDK's warning checks and validate-only parameters, through the validator.
visionpipe_add_test(core_param_warnings_test SOURCES param_warnings_test.cpp)
