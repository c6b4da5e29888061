#include "bm.hpp"

namespace visionpipe::stereo {

void BlockMatcher::Params::declare(ParamBinder<Params>& b) {
  b.field("num_disparities", &Params::num_disparities, "size of the disparity search range")
      .unit("px").range(16, 2048).check(checks::multiple_of(16));
  b.field("min_disparity", &Params::min_disparity, "smallest disparity searched").unit("px").range(-2048, 2048);
  b.field("block_size", &Params::block_size, "side of the SAD matching window")
      .unit("px").range(5, 255).check(checks::odd());
  b.field("pre_filter_type", &Params::pre_filter_type,
          "pre-filter: x-derivative (Sobel) or normalized response over pre_filter_size")
      .choices({"xsobel", "normalized_response"});
  b.field("pre_filter_size", &Params::pre_filter_size, "window of the normalized_response pre-filter")
      .unit("px").range(5, 255).check(checks::odd());
  b.field("pre_filter_cap", &Params::pre_filter_cap, "pre-filtered values are clipped to [-cap, cap]").range(1, 63);
  b.field("texture_threshold", &Params::texture_threshold,
          "pixels whose window has less texture than this are invalid").range(0, 1 << 30);
  b.field("uniqueness_ratio", &Params::uniqueness_ratio,
          "the best cost must beat the second best by this percentage, else invalid")
      .unit("%").range(0, 1000);
  b.field("speckle_window_size", &Params::speckle_window_size,
          "regions of at most this many pixels with one disparity are removed; 0 = off")
      .unit("px").range(0, 1 << 20);
  b.field("speckle_range", &Params::speckle_range, "largest disparity step inside one speckle region")
      .unit("px").range(0, 2048);
  b.field("disp12_max_diff", &Params::disp12_max_diff,
          "largest left-right disparity difference allowed; -1 = no left-right check")
      .unit("px").range(-1, 1 << 20);
  b.field("roi_context", &Params::roi_context,
          "image context kept around a ROI, beyond the block half-size and the disparity range")
      .unit("px").range(0, 1024);
  b.field("view", &Params::view,
          "left: the left view's map; right: the right view's, as cv::ximgproc::createRightMatcher computes it")
      .choices({"left", "right"});
  declare_working_range(b, &Params::num_disparities, &Params::min_disparity);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    check_speckle_range(p.speckle_window_size, p.speckle_range, issues);
  });
}

cv::Ptr<cv::StereoBM> BlockMatcher::make_matcher(const Params& p) {
  cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(p.num_disparities, p.block_size);
  bm->setMinDisparity(p.min_disparity);
  bm->setPreFilterType(p.pre_filter_type == "xsobel" ? cv::StereoBM::PREFILTER_XSOBEL
                                                     : cv::StereoBM::PREFILTER_NORMALIZED_RESPONSE);
  bm->setPreFilterSize(p.pre_filter_size);
  bm->setPreFilterCap(p.pre_filter_cap);
  bm->setTextureThreshold(p.texture_threshold);
  bm->setUniquenessRatio(p.uniqueness_ratio);
  bm->setSpeckleWindowSize(p.speckle_window_size);
  bm->setSpeckleRange(p.speckle_range);
  bm->setDisp12MaxDiff(p.disp12_max_diff);
  return bm;
}

BlockMatcher::BlockMatcher(const Params& params)
    : params_(params), matcher_(matcher_for_view(make_matcher(params_), params_.view)) {}

void BlockMatcher::process(ProcessContext& ctx) {
  const auto roi = ctx.get(kRoiPort);
  const OpenCvMatchSettings settings{params_.view, params_.block_size, params_.roi_context, /*need_gray=*/true,
                                     /*min_side=*/params_.block_size};
  ctx.put(kDisparity, match_opencv_frame(*matcher_, settings, ctx.require(kLeft), ctx.require(kRight), roi.get(),
                                         ctx.frame_index(), state_));
}

Metrics BlockMatcher::metrics() const { return state_.metrics(); }

}  // namespace visionpipe::stereo
