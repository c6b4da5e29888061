#include "support_points.hpp"

#include <limits>

namespace visionpipe::stereo {

void SupportPoints::Params::declare(ParamBinder<Params>& b) {
  b.field("num_disparities", &Params::num_disparities, "number of disparities searched for every support point")
      .unit("px").range(2, 1024);
  b.field("min_disparity", &Params::min_disparity, "smallest disparity searched").unit("px").range(-1024, 1024);
  b.field("grid_step", &Params::grid_step, "distance between support point candidates (ELAS candidate_stepsize)")
      .unit("px").range(1, 256);
  b.field("census_window", &Params::census_window, "side of the census window")
      .unit("px").range(kMinCensusWindow, kMaxCensusWindow).check(checks::odd());
  b.field("match_window", &Params::match_window, "side of the box whose census costs are summed per candidate")
      .unit("px").range(3, 15).check(checks::odd());
  b.field("min_texture", &Params::min_texture,
          "a candidate's left box needs this grey-level standard deviation, else it is not matched")
      .unit("DN").range(0, 255);
  b.field("uniqueness_ratio", &Params::uniqueness_ratio,
          "the best cost must beat every other (more than 1 px away) by this percentage, both ways")
      .unit("%").range(0, 99);
  b.field("max_lr_difference", &Params::max_lr_difference,
          "the right pixel matched back may land this far from the candidate's disparity").unit("px").range(0, 1024);
  b.field("neighbourhood", &Params::neighbourhood, "grid cells each way searched for a point's neighbours")
      .range(1, 100);
  b.field("neighbour_difference", &Params::neighbour_difference,
          "a neighbour supports a point when their disparities differ by at most this").unit("px").range(0, 1024);
  b.field("min_neighbours", &Params::min_neighbours,
          "a point with fewer supporting neighbours is removed as isolated; 0 = keep all").range(0, 10000);
  b.field("border_points", &Params::border_points,
          "corners: the 4 image corners get the disparity of the nearest point (ELAS); edges: also a point every "
          "grid_step px along the edges (the prior covers every pixel); none")
      .choices({"corners", "edges", "none"});
  b.field("view", &Params::view, "left: the left view's prior; right: the right view's (the pair matched mirrored)")
      .choices({"left", "right"});
}

support::SupportOptions SupportPoints::options_of(const Params& p) {
  support::SupportOptions o;
  o.min_disparity = p.min_disparity;
  o.num_disparities = p.num_disparities;
  o.grid_step = p.grid_step;
  o.census_window = p.census_window;
  o.match_window = p.match_window;
  o.min_texture = p.min_texture;
  o.uniqueness_ratio = p.uniqueness_ratio;
  o.max_lr_difference = p.max_lr_difference;
  o.neighbourhood = p.neighbourhood;
  o.neighbour_difference = p.neighbour_difference;
  o.min_neighbours = p.min_neighbours;
  o.border = p.border_points == "edges"   ? support::BorderPoints::kEdges
             : p.border_points == "corners" ? support::BorderPoints::kCorners
                                            : support::BorderPoints::kNone;
  return o;
}

SupportPoints::SupportPoints(const Params& params) : params_(params), options_(options_of(params)) {}

void SupportPoints::process(ProcessContext& ctx) {
  const Image& left = ctx.require(kLeft);
  const Image& right = ctx.require(kRight);
  const MatcherInputs in =
      prepare_inputs(left, right, /*need_gray=*/false, ctx.frame_index(), unused_left_, unused_right_);
  const bool right_view = params_.view == "right";
  Disparity prior, spread, sparse;
  for (Disparity* d : {&prior, &spread, &sparse}) {
    d->min_disparity = params_.min_disparity;
    d->num_disparities = params_.num_disparities;
    d->camera = right_view ? right.camera : left.camera;
  }
  const auto match_left = [&](const cv::Mat& l, const cv::Mat& r, cv::Mat& values) {
    const support::SupportCounts counts = matcher_.match(l, r, options_, points_);
    support::triangulated_prior(points_, l.size(), values, &spread_scratch_);
    support::support_map(points_, l.size(), support_scratch_);
    return counts;
  };
  const support::SupportCounts counts = right_view
                                            ? match_right_view_mirrored(in.left, in.right, mirror_, prior.values, match_left)
                                            : match_left(in.left, in.right, prior.values);
  if (right_view) {
    cv::flip(support_scratch_, sparse.values, 1);
    cv::flip(spread_scratch_, spread.values, 1);
  } else {
    sparse.values = support_scratch_.clone();
    spread.values = spread_scratch_.clone();
  }
  counts_ += counts;
  covered_pixels_ += cv::countNonZero(prior.values > -std::numeric_limits<float>::max());
  pixels_ += static_cast<double>(prior.values.total());
  ++frames_;
  ctx.put(kPrior, std::move(prior));
  ctx.put(kSpread, std::move(spread));
  ctx.put(kSupport, std::move(sparse));
}

Metrics SupportPoints::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["candidates_count"] = static_cast<double>(counts_.candidates);
  m.values["support_points_count"] = static_cast<double>(counts_.kept);
  m.values["textureless_count"] = static_cast<double>(counts_.textureless);
  m.values["ambiguous_count"] = static_cast<double>(counts_.ambiguous);
  m.values["inconsistent_count"] = static_cast<double>(counts_.inconsistent);
  m.values["isolated_count"] = static_cast<double>(counts_.isolated);
  if (pixels_ > 0) m.values["prior_coverage_pct"] = 100.0 * covered_pixels_ / pixels_;
  return m;
}

}  // namespace visionpipe::stereo
