#include "sgm.hpp"

#include <algorithm>

namespace visionpipe::stereo {

void OwnSemiGlobalMatcher::Params::declare(ParamBinder<Params>& b) {
  b.field("num_disparities", &Params::num_disparities,
          "number of disparities searched; time and memory grow linearly with it").unit("px").range(2, 1024);
  b.field("min_disparity", &Params::min_disparity, "smallest disparity searched").unit("px").range(-1024, 1024);
  declare_data_term_params(b, {"census", "bt", "rank", "zncc"});
  b.field("data_truncation", &Params::data_truncation, "bt only: the data cost is capped here (grey levels)")
      .range(1, 255);
  b.field("p1", &Params::p1, "penalty of a disparity change of 1 px between path neighbours (data-term units)")
      .range(0, sgm::kMaxSgmPenalty);
  b.field("p2", &Params::p2,
          "penalty of a larger disparity jump (data-term units), lowered across intensity edges; >= p1")
      .range(0, sgm::kMaxSgmPenalty);
  declare_smoothness_width(b, "p2", 320);
  b.field("p2_intensity_scale", &Params::p2_intensity_scale,
          "P2 = max(p1, p2 * T / (T + |dI|)) with T this many grey levels; 0 = p2 everywhere").range(0, 255);
  b.field("uniqueness_ratio", &Params::uniqueness_ratio,
          "the best aggregated cost must beat every other (more than 1 px away) by this percentage, else "
          "invalid; 0 = off")
      .unit("%").range(0, 99);
  b.field("subpixel", &Params::subpixel, "refine by the parabola through the neighbouring costs");
  b.field("median_filter", &Params::median_filter,
          "3x3 median of the valid disparities after the winner-take-all (Hirschmueller 2008)");
  b.field("prior_radius", &Params::prior_radius,
          "with a prior input: disparities within this (+ prior_spread) of the prior cost nothing extra").unit("px").range(0, 1024);
  b.field("prior_penalty", &Params::prior_penalty,
          "with a prior input: cost added to every disparity further than prior_radius (+ prior_spread) from it "
          "(data-term units); "
          "0 = the prior is ignored")
      .range(0, sgm::kMaxPriorPenalty);
  b.field("view", &Params::view, "left: the left view's map; right: the right view's (the pair matched mirrored)")
      .choices({"left", "right"});
  declare_working_range(b, &Params::num_disparities, &Params::min_disparity);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.p2 < p.p1)
      issues.push_back({"p2", "must be at least p1 = " + std::to_string(p.p1) + ", got " + std::to_string(p.p2)});
  });
}

sgm::SgmOptions OwnSemiGlobalMatcher::options_of(const Params& p) {
  sgm::SgmOptions o;
  copy_common_matcher_options(p, o);
  o.p1 = p.p1;
  o.p2 = p.p2;
  o.p2_intensity_scale = p.p2_intensity_scale;
  o.uniqueness_ratio = p.uniqueness_ratio;
  o.subpixel = p.subpixel;
  o.median_filter = p.median_filter;
  o.prior_radius = p.prior_radius;
  o.prior_penalty = p.prior_penalty;
  return o;
}

OwnSemiGlobalMatcher::OwnSemiGlobalMatcher(const Params& params) : params_(params), options_(options_of(params)) {}

void OwnSemiGlobalMatcher::process(ProcessContext& ctx) {
  const Image& left = ctx.require(kLeft);
  const Image& right = ctx.require(kRight);
  const MatcherInputs in =
      prepare_inputs(left, right, /*need_gray=*/false, ctx.frame_index(), unused_left_, unused_right_);
  Disparity out;
  out.min_disparity = params_.min_disparity;
  out.num_disparities = params_.num_disparities;
  const bool right_view = params_.view == "right";
  out.camera = right_view ? right.camera : left.camera;
  const auto prior = ctx.get(kPrior);
  const auto spread = ctx.get(kPriorSpread);
  check_prior_inputs(prior.get(), spread.get(), in.left.size(), out.camera, params_.view, ctx.frame_index());
  const cv::Mat* prior_values = nullptr;
  const cv::Mat* spread_values = nullptr;
  if (prior) {
    // The right view is matched mirrored: so are its prior and spread.
    if (right_view) cv::flip(prior->values, mirrored_prior_, 1);
    prior_values = right_view ? &mirrored_prior_ : &prior->values;
  }
  if (spread) {
    if (right_view) cv::flip(spread->values, mirrored_spread_, 1);
    spread_values = right_view ? &mirrored_spread_ : &spread->values;
  }
  // The full pair's width: the resolution sets the jump penalty (matcher_common.hpp).
  options_.p2 = std::max(params_.p1, scaled_to_width(params_.p2, in.left.cols, params_.smoothness_width));
  const auto match_left = [&](const cv::Mat& l, const cv::Mat& r, cv::Mat& values) {
    return matcher_.match(l, r, options_, values, prior_values, spread_values);
  };
  const std::int64_t rejected = right_view ? match_right_view_mirrored(in.left, in.right, mirror_, out.values, match_left)
                                           : match_left(in.left, in.right, out.values);
  rejected_ += static_cast<std::uint64_t>(rejected);
  last_p2_ = options_.p2;
  ++frames_;
  ctx.put(kDisparity, std::move(out));
}

Metrics OwnSemiGlobalMatcher::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["uniqueness_invalidated_count"] = static_cast<double>(rejected_);
  m.values["sgm_p2"] = static_cast<double>(last_p2_);
  m.values["sgm_memory_bytes"] = static_cast<double>(matcher_.memory_bytes());
  return m;
}

}  // namespace visionpipe::stereo
