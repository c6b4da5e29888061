// Registration of eval.top_view (see CMakeLists.txt there: every <family>_stages.hpp in plugins/eval
// provides register_<family>_stages).
#pragma once

#include <visionpipe/visionpipe.hpp>

#include "top_view.hpp"

namespace visionpipe::eval {

inline void register_top_view_stages(Registrar& registrar) { registrar.add<TopView>(); }

}  // namespace visionpipe::eval
