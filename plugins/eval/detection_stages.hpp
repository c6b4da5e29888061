// Registration of the detection evaluation stage of the eval plugin (see CMakeLists.txt there:
// every <family>_stages.hpp in plugins/eval provides register_<family>_stages).
#pragma once

#include <visionpipe/visionpipe.hpp>

#include "detection.hpp"

namespace visionpipe::eval {

inline void register_detection_stages(Registrar& registrar) { registrar.add<DetectionEval>(); }

}  // namespace visionpipe::eval
