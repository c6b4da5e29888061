// The eval plugin's entry point. Stages register through the generated list (see CMakeLists.txt).
#include <visionpipe/visionpipe.hpp>

#include "eval_stages.inc"
#include "stereo/stereo_geometry.hpp"

VISIONPIPE_PLUGIN("eval", "0.1.0", "evaluation against ground truth: disparity maps, target positions") {
  // Families may use the stereo packet types (stereo.geometry, stereo.roi) on their ports.
  visionpipe::stereo::add_packet_types(registrar);
  visionpipe::eval::register_all_stages(registrar);
}
