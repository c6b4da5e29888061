#include "passthrough.hpp"

VISIONPIPE_PLUGIN("util", "0.1.0", "utility stages: pass-through") {
  registrar.add<visionpipe::util::Passthrough>();
}
