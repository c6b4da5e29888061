# Validation of large documents: linear in their size. Each test has a generous limit instead of a
# timing assert (the machine may be busy): a quadratic step turns minutes into hours, not 10 %.
visionpipe_add_test(core_scale_test SOURCES scale_test.cpp TIMEOUT 300)
target_include_directories(core_scale_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/core/pipeline)
