# Parser and validator: every diagnostic kind, extends, --set, parameter decoding.
visionpipe_add_test(core_pipeline_test
  SOURCES pipeline_test.cpp validate_test.cpp decode_param_test.cpp document_test.cpp)
