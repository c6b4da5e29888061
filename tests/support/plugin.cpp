#include "test_stages.hpp"

VISIONPIPE_PLUGIN("test", "0.1.0", "stages for testing the executor and the harness") {
  using namespace visionpipe_test;
  registrar.add_packet_type<TestNumber>();
  registrar.add<Counter>();
  registrar.add<Add>();
  registrar.add<Scale>();
  registrar.add<Readings>();
  registrar.add<Sleep>();
  registrar.add<Meet>();
  registrar.add<Record>();
  registrar.add<Fail>();
  registrar.add<ImageSource>();
  registrar.add<OrderCheck>();
  registrar.add<ParamsProbe>();
}
