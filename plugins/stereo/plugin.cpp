#include "bm.hpp"
#include "gc.hpp"
#include "ncc.hpp"
#include "rectify.hpp"
#include "rectify_detections.hpp"
#include "sgbm.hpp"
#include "wls_filter.hpp"

VISIONPIPE_PLUGIN("stereo", "0.1.0", "stereo rectification (images, and boxes found before it), BM / SGBM (OpenCV) and graph-cut and ZNCC matching, WLS filtering") {
  registrar.add<visionpipe::stereo::Rectify>();
  registrar.add<visionpipe::stereo::RectifyDetections>();
  registrar.add<visionpipe::stereo::BlockMatcher>();
  registrar.add<visionpipe::stereo::SemiGlobalMatcher>();
  registrar.add<visionpipe::stereo::GraphCutMatcher>();
  registrar.add<visionpipe::stereo::NccMatcher>();
  registrar.add<visionpipe::stereo::WlsFilter>();
}
