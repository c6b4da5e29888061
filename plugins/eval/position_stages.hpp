// Registration of the position evaluation stage of the eval plugin (see CMakeLists.txt there:
// every <family>_stages.hpp in plugins/eval provides register_<family>_stages).
#pragma once

#include <visionpipe/visionpipe.hpp>

#include "position.hpp"

namespace visionpipe::eval {

inline void register_position_stages(Registrar& registrar) { registrar.add<Position>(); }

}  // namespace visionpipe::eval
