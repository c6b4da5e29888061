#include "gate.hpp"
#include "passthrough.hpp"

VISIONPIPE_PLUGIN("util", "0.1.0", "utility stages: pass-through, gate") {
  registrar.add<visionpipe::util::Passthrough>();
  registrar.add<visionpipe::util::Gate>();
}
