// The eval plugin's entry point. Stages register through the generated list (see CMakeLists.txt).
#include <visionpipe/visionpipe.hpp>

#include "eval_stages.inc"

VISIONPIPE_PLUGIN("eval", "0.1.0", "evaluation against ground truth: disparity maps, target positions, detections, trajectories") {
  visionpipe::eval::register_all_stages(registrar);
}
