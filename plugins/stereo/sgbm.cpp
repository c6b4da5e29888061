#include "sgbm.hpp"

namespace visionpipe::stereo {

void SemiGlobalMatcher::Params::declare(ParamBinder<Params>& b) {
  b.field("num_disparities", &Params::num_disparities, "size of the disparity search range")
      .unit("px").range(16, 2048).check(checks::multiple_of(16));
  b.field("min_disparity", &Params::min_disparity, "smallest disparity searched").unit("px").range(-2048, 2048);
  b.field("block_size", &Params::block_size, "side of the matching window (1 = pixel-wise)")
      .unit("px").range(1, 255).check(checks::odd());
  b.field("p1", &Params::p1, "smoothness penalty for a disparity change of 1 px (8*channels*block_size^2 is usual)")
      .range(1, 1 << 24).reconfigurable();
  b.field("p2", &Params::p2, "smoothness penalty for larger changes; must exceed p1 (32*channels*block_size^2 is usual)")
      .range(2, 1 << 24).reconfigurable();
  b.field("disp12_max_diff", &Params::disp12_max_diff,
          "left-right check tolerance; OpenCV's SGBM always checks (values <= 0 would silently mean 1)")
      .unit("px").range(1, 1 << 20);
  b.field("pre_filter_cap", &Params::pre_filter_cap,
          "x-derivative clip value; OpenCV uses max(cap, 15) | 1, so only odd values from 15 are distinct")
      .range(15, 127).check(checks::odd());
  b.field("uniqueness_ratio", &Params::uniqueness_ratio,
          "the best cost must beat the second best by this percentage, else invalid").unit("%").range(0, 100)
      .reconfigurable();
  b.field("speckle_window_size", &Params::speckle_window_size,
          "regions of at most this many pixels with one disparity are removed; 0 = off")
      .unit("px").range(0, 1 << 20);
  b.field("speckle_range", &Params::speckle_range, "largest disparity step inside one speckle region")
      .unit("px").range(0, 2048);
  b.field("mode", &Params::mode,
          "sgbm: 5 directions; hh: full 8-path (much memory); sgbm_3way: 3 directions, fastest; hh4: 4 paths")
      .choices({"sgbm", "hh", "sgbm_3way", "hh4"});
  b.field("roi_context", &Params::roi_context,
          "image context kept around a ROI, beyond the block half-size and the disparity range")
      .unit("px").range(0, 1024);
  b.field("view", &Params::view,
          "left: the left view's map; right: the right view's, as cv::ximgproc::createRightMatcher computes it")
      .choices({"left", "right"});
  declare_working_range(b, &Params::num_disparities, &Params::min_disparity);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.p2 <= p.p1)
      issues.push_back({"p2", "must be greater than p1 = " + std::to_string(p.p1) + ", got " + std::to_string(p.p2) +
                                  " (OpenCV would silently use p1 + 1)"});
    check_speckle_range(p.speckle_window_size, p.speckle_range, issues);
  });
}

int SemiGlobalMatcher::mode_flag(const std::string& mode) {
  if (mode == "hh") return cv::StereoSGBM::MODE_HH;
  if (mode == "sgbm_3way") return cv::StereoSGBM::MODE_SGBM_3WAY;
  if (mode == "hh4") return cv::StereoSGBM::MODE_HH4;
  return cv::StereoSGBM::MODE_SGBM;
}

cv::Ptr<cv::StereoSGBM> SemiGlobalMatcher::make_matcher(const Params& p) {
  return cv::StereoSGBM::create(p.min_disparity, p.num_disparities, p.block_size, p.p1, p.p2, p.disp12_max_diff,
                                p.pre_filter_cap, p.uniqueness_ratio, p.speckle_window_size, p.speckle_range,
                                mode_flag(p.mode));
}

SemiGlobalMatcher::SemiGlobalMatcher(const Params& params)
    : params_(params), matcher_(matcher_for_view(make_matcher(params_), params_.view)) {}

void SemiGlobalMatcher::reconfigure(const OpenContext&, const Params& params) {
  params_ = params;
  matcher_ = matcher_for_view(make_matcher(params_), params_.view);
}

void SemiGlobalMatcher::process(ProcessContext& ctx) {
  const auto roi = ctx.get(kRoiPort);
  const OpenCvMatchSettings settings{params_.view, params_.block_size, params_.roi_context, /*need_gray=*/false,
                                     /*min_side=*/0};
  ctx.put(kDisparity, match_opencv_frame(*matcher_, settings, ctx.require(kLeft), ctx.require(kRight), roi.get(),
                                         ctx.frame_index(), state_));
}

Metrics SemiGlobalMatcher::metrics() const { return state_.metrics(); }

}  // namespace visionpipe::stereo
