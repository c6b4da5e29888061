#include "gc.hpp"

#include <stdexcept>

#include <opencv2/core.hpp>

namespace visionpipe::stereo {

void GraphCutMatcher::Params::declare(ParamBinder<Params>& b) {
  b.field("num_disparities", &Params::num_disparities,
          "number of disparities searched (labels); time and memory grow linearly with it")
      .unit("px").range(2, 1024);
  b.field("min_disparity", &Params::min_disparity, "smallest disparity searched").unit("px").range(-1024, 1024);
  declare_data_term_params(b, {"bt", "census", "rank", "zncc"});
  const struct {
    const char* name;
    int Params::*field;
    const char* doc;
  } weights[] = {
      {"census_weight", &Params::census_weight, "census only: data cost of one differing census bit"},
      {"rank_weight", &Params::rank_weight, "rank only: data cost of one rank level of difference"},
      {"zncc_weight", &Params::zncc_weight, "zncc only: data cost of 1/32 of (1 - ZNCC)"},
  };
  for (const auto& weight : weights)
    b.field(weight.name, weight.field, std::string(weight.doc) + " (grey levels, the unit of lambda)").range(1, 255);
  b.field("data_truncation", &Params::data_truncation,
          "the data cost is capped here, in grey levels (robust to occlusion and specularities)")
      .range(1, 255);
  b.field("lambda", &Params::lambda,
          "smoothness weight in grey levels per unit of V across an intensity edge: a 1-px step costs "
          "lambda, a larger jump lambda x smoothness_truncation (truncated_linear) or any change lambda "
          "(potts); 0 = winner-take-all")
      .range(0, 65535);
  declare_smoothness_width(b, "lambda", 450);
  b.field("edge_threshold", &Params::edge_threshold,
          "neighbours whose left-image intensities differ by less than this are in a uniform region; "
          "-1 = read from the image: edge_scale x the median neighbour difference")
      .unit("grey levels").range(-1, 256);
  b.field("edge_scale", &Params::edge_scale,
          "edge_threshold -1 only: the threshold in multiples of the left image's median 4-neighbour "
          "difference (follows the image's contrast and scale)")
      .range(0.25, 32.0);
  b.field("edge_factor", &Params::edge_factor,
          "lambda is multiplied by this inside uniform regions (disparity edges follow intensity edges)")
      .range(1, 64);
  b.field("smoothness", &Params::smoothness,
          "potts: any change costs the same; truncated_linear: cost grows with |d_p - d_q| up to "
          "smoothness_truncation")
      .choices({"potts", "truncated_linear"});
  b.field("smoothness_truncation", &Params::smoothness_truncation,
          "truncated_linear only: |d_p - d_q| is capped here").unit("px").range(1, 1024);
  b.field("max_cycles", &Params::max_cycles,
          "expansion cycles (one move per disparity) at most; stops earlier when a cycle lowers nothing")
      .range(1, 100);
  b.field("search", &Params::search,
          "full: every pixel searches the whole range; support_points: ELAS's support points are matched "
          "first (stereo.support_points' defaults) and each pixel searches only their triangulated prior "
          "+- (prior_radius + the triangle's spread), pixels outside every triangle the whole range")
      .choices({"full", "support_points"});
  b.field("prior_radius", &Params::prior_radius,
          "with a prior (search: support_points or the prior input): disparities within this (+ spread) of "
          "the prior are searched")
      .unit("px").range(0, 1024);
  b.field("max_flow", &Params::max_flow,
          "minimum-cut solver: own (Boykov-Kolmogorov on the pixel grid) or boost "
          "(boost::boykov_kolmogorov_max_flow; the same cut, slower)")
      .choices({"own", "boost"});
  b.field("disp12_max_diff", &Params::disp12_max_diff,
          "left-right check: -1 = none (every matchable pixel keeps its disparity); >= 0 also matches the "
          "other view (twice the time) and invalidates pixels whose match disagrees by more than this")
      .unit("px").range(-1, 1024);
  b.field("roi_context", &Params::roi_context,
          "image context kept around a ROI, beyond the disparity range").unit("px").range(0, 1024);
  b.field("view", &Params::view, "left: the left view's map; right: the right view's (the pair matched mirrored)")
      .choices({"left", "right"});
  declare_working_range(b, &Params::num_disparities, &Params::min_disparity);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    const long long largest = static_cast<long long>(p.lambda) * p.edge_factor *
                              (p.smoothness == "potts" ? 1 : p.smoothness_truncation);
    if (largest > (1 << 24))
      issues.push_back({"lambda", "lambda * edge_factor" + std::string(p.smoothness == "potts" ? "" :
                                                                         " * smoothness_truncation") +
                                      " = " + std::to_string(largest) +
                                      " exceeds 16777216, the largest pair cost the cut capacities hold"});
  });
}

gc::GcOptions GraphCutMatcher::options_of(const Params& p) {
  gc::GcOptions o;
  copy_common_matcher_options(p, o);
  o.census_weight = p.census_weight;
  o.rank_weight = p.rank_weight;
  o.zncc_weight = p.zncc_weight;
  o.lambda = p.lambda;  // scaled to the pair's width per frame (scaled_to_width)
  o.edge_threshold = p.edge_threshold;
  o.edge_scale = p.edge_scale;
  o.edge_factor = p.edge_factor;
  o.smoothness = p.smoothness == "truncated_linear" ? gc::Smoothness::kTruncatedLinear : gc::Smoothness::kPotts;
  o.smoothness_truncation = p.smoothness_truncation;
  o.max_cycles = p.max_cycles;
  o.solver = p.max_flow == "boost" ? gc::Solver::kBoost : gc::Solver::kOwn;
  o.prior_radius = p.prior_radius;
  return o;
}

GraphCutMatcher::GraphCutMatcher(const Params& params) : params_(params), options_(options_of(params)) {
  // stereo.support_points' defaults, over this matcher's range and census window.
  support_options_.min_disparity = params.min_disparity;
  support_options_.num_disparities = params.num_disparities;
  support_options_.census_window = params.census_window;
}

namespace {

// Labels -> float disparities; a pixel none of whose candidates x - d lies inside the matched
// image had nothing to match (its label came from the smoothness term alone): kInvalid.
void labels_to_disparity(const cv::Mat& labels, int min_disparity, int num_disparities, cv::Mat& out) {
  out.create(labels.size(), CV_32FC1);
  const int max_disparity = min_disparity + num_disparities - 1;
  for (int y = 0; y < labels.rows; ++y) {
    const std::int16_t* src = labels.ptr<std::int16_t>(y);
    float* dst = out.ptr<float>(y);
    for (int x = 0; x < labels.cols; ++x) {
      const bool matchable = x - min_disparity >= 0 && x - max_disparity <= labels.cols - 1;
      dst[x] = matchable ? static_cast<float>(min_disparity + src[x]) : Disparity::kInvalid;
    }
  }
}

}  // namespace

gc::GcResult GraphCutMatcher::match_one(const cv::Mat& left, const cv::Mat& right, bool right_view,
                                        ProcessContext& ctx, cv::Mat& values, const Prior* prior) {
  const auto match_left = [&](const cv::Mat& l, const cv::Mat& r, cv::Mat& out) {
    const cv::Mat* prior_values = nullptr;
    const cv::Mat* spread_values = nullptr;
    if (prior) {  // the right view is matched mirrored: so is its prior (the input is not written)
      if (right_view) {
        cv::flip(prior->values, mirrored_prior_, 1);
        if (!prior->spread.empty()) cv::flip(prior->spread, mirrored_spread_, 1);
      }
      prior_values = right_view ? &mirrored_prior_ : &prior->values;
      spread_values = prior->spread.empty() ? nullptr : right_view ? &mirrored_spread_ : &prior->spread;
    } else if (params_.search == "support_points") {
      support_.match(l, r, support_options_, points_);
      support::triangulated_prior(points_, l.size(), own_prior_, &own_spread_);
      prior_values = &own_prior_;
      spread_values = &own_spread_;
    }
    gc::GcResult result =
        matcher_.match(l, r, options_, [&ctx] { return ctx.stop_requested(); }, prior_values, spread_values);
    labels_to_disparity(result.labels, params_.min_disparity, params_.num_disparities, out);
    return result;
  };
  if (!right_view) return match_left(left, right, values);
  return match_right_view_mirrored(left, right, mirror_, values, match_left);
}

gc::GcResult GraphCutMatcher::match_checked(const cv::Mat& left, const cv::Mat& right, bool right_view,
                                            ProcessContext& ctx, cv::Mat& values, const Prior* prior) {
  gc::GcResult r = match_one(left, right, right_view, ctx, values, prior);
  if (params_.disp12_max_diff < 0 || r.cancelled) return r;
  // Left-right check: the other view's map, then keep a pixel only where the pixel it matches
  // carries the same disparity (within disp12_max_diff). Occluded pixels fail it.
  const gc::GcResult other = match_one(left, right, !right_view, ctx, other_values_, nullptr);
  if (other.cancelled) {
    r.cancelled = true;
    return r;
  }
  const int sign = right_view ? 1 : -1;  // the matching pixel: x - d from the left view, x + d from the right
  for (int y = 0; y < values.rows; ++y) {
    float* row = values.ptr<float>(y);
    const float* partner = other_values_.ptr<float>(y);
    for (int x = 0; x < values.cols; ++x) {
      if (!Disparity::is_valid(row[x])) continue;
      const int xo = x + sign * static_cast<int>(row[x]);
      const bool consistent = xo >= 0 && xo < values.cols && Disparity::is_valid(partner[xo]) &&
                              std::abs(partner[xo] - row[x]) <= static_cast<float>(params_.disp12_max_diff);
      if (!consistent) {
        row[x] = Disparity::kInvalid;
        ++checked_out_;
      }
    }
  }
  return r;
}

void GraphCutMatcher::process(ProcessContext& ctx) {
  const Image& left = ctx.require(kLeft);
  const Image& right = ctx.require(kRight);
  const auto roi = ctx.get(kRoiPort);
  const std::uint64_t frame = ctx.frame_index();
  const MatcherInputs in = prepare_inputs(left, right, /*need_gray=*/false, frame, unused_left_, unused_right_);
  check_roi_request(roi.get(), params_.view, left, frame);
  const auto prior_map = ctx.get(kPrior);
  const auto spread_map = ctx.get(kPriorSpread);
  check_prior_inputs(prior_map.get(), spread_map.get(), in.left.size(), params_.view == "right" ? right.camera : left.camera,
                     params_.view, frame);
  Prior prior;
  if (prior_map) {
    prior.values = prior_map->values;
    if (spread_map) prior.spread = spread_map->values;
  }

  Disparity out;
  out.min_disparity = params_.min_disparity;
  out.num_disparities = params_.num_disparities;
  out.camera = params_.view == "right" ? right.camera : left.camera;
  const bool right_view = params_.view == "right";
  // The full pair's width, also when a ROI's crop is matched: the resolution, not the region.
  options_.lambda = scaled_to_width(params_.lambda, in.left.cols, params_.smoothness_width);
  // A pair GcMatcher refuses is a visionpipe::Error; the executor names the frame.
  gc::GcResult result;
  if (!roi) {
    result = match_checked(in.left, in.right, right_view, ctx, out.values, prior_map ? &prior : nullptr);
  } else {
    out.values.create(in.left.size(), CV_32FC1);
    out.values.setTo(Disparity::kInvalid);
    const RoiPlan plan = plan_roi(roi->rect, in.left.size(), params_.min_disparity, params_.num_disparities,
                                  params_.roi_context, /*min_size=*/2);
    ++roi_frames_;
    if (plan.roi.empty()) {
      ++frames_;
      ctx.put(kDisparity, std::move(out));
      return;
    }
    cv::Mat crop_values;
    Prior cropped;
    if (prior_map) {
      cropped.values = prior.values(plan.crop);
      if (!prior.spread.empty()) cropped.spread = prior.spread(plan.crop);
    }
    result = match_checked(in.left(plan.crop), in.right(plan.crop), false, ctx, crop_values,
                           prior_map ? &cropped : nullptr);
    crop_values(cv::Rect(plan.roi.tl() - plan.crop.tl(), plan.roi.size())).copyTo(out.values(plan.roi));
  }
  if (result.cancelled) {
    ++cancelled_frames_;  // the run is stopping: the half-optimised map is not emitted
    return;
  }
  ++frames_;
  moves_ += static_cast<std::uint64_t>(result.moves);
  skipped_moves_ += static_cast<std::uint64_t>(result.moves_skipped);
  last_cycles_ = result.cycles;
  last_initial_energy_ = result.initial_energy;
  last_final_energy_ = result.final_energy();
  last_edge_threshold_ = result.edge_threshold;
  last_lambda_ = options_.lambda;
  last_searched_labels_ = result.searched_labels;
  ctx.put(kDisparity, std::move(out));
}

Metrics GraphCutMatcher::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["roi_frames_count"] = static_cast<double>(roi_frames_);
  m.values["cancelled_frames_count"] = static_cast<double>(cancelled_frames_);
  m.values["lr_check_invalidated_count"] = static_cast<double>(checked_out_);
  m.values["gc_iterations"] = last_cycles_;
  m.values["gc_moves_count"] = static_cast<double>(moves_);
  m.values["gc_moves_skipped_count"] = static_cast<double>(skipped_moves_);
  m.values["gc_energy_initial"] = last_initial_energy_;
  m.values["gc_energy_final"] = last_final_energy_;
  m.values["gc_edge_threshold"] = last_edge_threshold_;
  m.values["gc_lambda"] = last_lambda_;
  m.values["gc_searched_labels"] = last_searched_labels_;
  m.values["gc_memory_bytes"] = static_cast<double>(matcher_.memory_bytes());
  return m;
}

}  // namespace visionpipe::stereo
