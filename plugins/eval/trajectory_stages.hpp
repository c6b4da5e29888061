// Registration of the trajectory evaluation stage of the eval plugin (see CMakeLists.txt there:
// every <family>_stages.hpp in plugins/eval provides register_<family>_stages).
#pragma once

#include <visionpipe/visionpipe.hpp>

#include "trajectory.hpp"

namespace visionpipe::eval {

inline void register_trajectory_stages(Registrar& registrar) { registrar.add<Trajectory>(); }

}  // namespace visionpipe::eval
