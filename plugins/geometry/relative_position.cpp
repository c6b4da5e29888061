#include "relative_position.hpp"

#include <cmath>

#include "targets.hpp"

namespace visionpipe::geometry {

void RelativePosition::Params::declare(ParamBinder<Params>& b) {
  b.field("from_id", &Params::from_id, "the id of the target the displacement starts at, in `from`; -1 = its first point")
      .range(-1, 1e9);
  b.field("to_id", &Params::to_id, "the id of the target it ends at, in `to`; -1 = its first point").range(-1, 1e9);
  b.field("output_id", &Params::output_id, "the id the displacement is given (so an evaluation matches it)")
      .range(0, 1e9);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.from_id >= 0 && p.from_id == p.to_id)
      issues.push_back({"to_id", "from_id and to_id are both " + std::to_string(p.from_id) +
                                     ": the displacement of a target from itself is zero"});
  });
}

Contract RelativePosition::contract() {
  return Contract{}
      .input(kFrom)
      .input(kTo)
      .output(kRelative)
      .output(kDistance)
      .metric("calls_count", "count", MetricGoal::kNone, "calls (frames) received")
      .metric("measured_count", "count", MetricGoal::kNone, "displacements emitted (both targets present)")
      .metric("missing_count", "count", MetricGoal::kNone, "calls lacking either target: nothing emitted")
      .metric("mean_distance_m", "m", MetricGoal::kNone, "mean distance between the two targets")
      .metric("last_distance_m", "m", MetricGoal::kNone, "the last distance between them");
}

void RelativePosition::process(ProcessContext& ctx) {
  ++calls_;
  const std::shared_ptr<const Points3D> from = ctx.get(kFrom), to = ctx.get(kTo);
  const std::optional<size_t> a = from ? index_with_id(*from, params_.from_id) : std::nullopt;
  const std::optional<size_t> b = to ? index_with_id(*to, params_.to_id) : std::nullopt;
  if (!a || !b) {
    ++missing_;
    return;
  }
  if (from->frame != to->frame)
    VP_THROW("frame " << ctx.frame_index() << ": 'from' is in frame '" << from->frame << "', 'to' in '" << to->frame
                      << "'; move both into one frame first (geometry.transform)");
  const cv::Point3d d = to->points[*b] - from->points[*a];
  Points3D relative;
  relative.frame = from->frame;
  relative.points = {d};
  relative.ids = {params_.output_id};
  if (*a < from->covariance.size() && *b < to->covariance.size())
    relative.covariance = {from->covariance[*a] + to->covariance[*b]};
  const double distance = std::sqrt(d.dot(d));
  ++measured_;
  sum_distance_ += distance;
  last_distance_ = distance;
  ctx.put(kRelative, std::move(relative));
  ctx.put(kDistance, Scalar{distance, "m"});
}

Metrics RelativePosition::metrics() const {
  Metrics m;
  m.values["calls_count"] = static_cast<double>(calls_);
  m.values["measured_count"] = static_cast<double>(measured_);
  m.values["missing_count"] = static_cast<double>(missing_);
  m.values["mean_distance_m"] =
      measured_ ? sum_distance_ / static_cast<double>(measured_) : std::numeric_limits<double>::quiet_NaN();
  m.values["last_distance_m"] = last_distance_;
  return m;
}

}  // namespace visionpipe::geometry
