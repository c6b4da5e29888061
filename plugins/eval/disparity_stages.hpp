// Registration of the disparity evaluation stages of the eval plugin (see CMakeLists.txt there:
// every <family>_stages.hpp in plugins/eval provides register_<family>_stages).
#pragma once

#include <visionpipe/visionpipe.hpp>

#include "disparity_eval.hpp"

namespace visionpipe::eval {

inline void register_disparity_stages(Registrar& registrar) { registrar.add<DisparityEval>(); }

}  // namespace visionpipe::eval
