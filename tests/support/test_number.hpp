// The test plugin's own packet type, "test.number": proves that a plugin can add a packet type that
// the core has never heard of and route it between stages. Tests include this header to read
// test.number packets (type identity is by name, so it works across the plugin boundary).
#pragma once

#include <visionpipe/packet.hpp>

namespace visionpipe_test {

struct TestNumber {
  double value = 0.0;
};

}  // namespace visionpipe_test

VISIONPIPE_PACKET_TYPE(visionpipe_test::TestNumber, "test.number",
                       "a number (the test plugin's own packet type)");
