#include "bm.hpp"
#include "disparity_filters.hpp"
#include "gc.hpp"
#include "ncc.hpp"
#include "rectify.hpp"
#include "rectify_detections.hpp"
#include "sgbm.hpp"
#include "sgm.hpp"
#include "support_points.hpp"
#include "wls_filter.hpp"

VISIONPIPE_PLUGIN("stereo", "0.1.0", "stereo rectification (images, and boxes found before it), BM / SGBM (OpenCV), semi-global (census, with a support-point prior), graph-cut and ZNCC matching, WLS filtering, left-right check, speckle removal") {
  registrar.add<visionpipe::stereo::Rectify>();
  registrar.add<visionpipe::stereo::RectifyDetections>();
  registrar.add<visionpipe::stereo::BlockMatcher>();
  registrar.add<visionpipe::stereo::SemiGlobalMatcher>();
  registrar.add<visionpipe::stereo::OwnSemiGlobalMatcher>();
  registrar.add<visionpipe::stereo::SupportPoints>();
  registrar.add<visionpipe::stereo::GraphCutMatcher>();
  registrar.add<visionpipe::stereo::NccMatcher>();
  registrar.add<visionpipe::stereo::WlsFilter>();
  registrar.add<visionpipe::stereo::LeftRightCheck>();
  registrar.add<visionpipe::stereo::SmallSegmentRemoval>();
}
