// Registration of the angle evaluation stage of the eval plugin (see CMakeLists.txt there:
// every <family>_stages.hpp in plugins/eval provides register_<family>_stages).
#pragma once

#include <visionpipe/visionpipe.hpp>

#include "angle.hpp"

namespace visionpipe::eval {

inline void register_angle_stages(Registrar& registrar) { registrar.add<AngleEval>(); }

}  // namespace visionpipe::eval
