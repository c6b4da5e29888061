#include "goal_distance.hpp"

#include <cmath>

#include "targets.hpp"

namespace visionpipe::geometry {

void GoalDistance::Params::declare(ParamBinder<Params>& b) {
  b.field("goal_m", &Params::goal_m, "the goal point in `frame` (x, y, z)").unit("m").range(-1e6, 1e6)
      .check(checks::list_size(3));
  b.field("frame", &Params::frame, "the goal's frame; the points must arrive in it").required()
      .check(checks::non_empty()).frame_name();
  b.field("id", &Params::id, "the target measured: its point id; -1 = the first point").range(-1, 1e9);
  b.field("planar", &Params::planar, "measure on the x-y plane of `frame` (a floor), not in 3-D");
}

Contract GoalDistance::contract() {
  return Contract{}
      .input(kPoints)
      .output(kDistance)
      .metric("calls_count", "count", MetricGoal::kNone, "packets of points received")
      .metric("measured_count", "count", MetricGoal::kNone, "distances emitted (calls holding the target)")
      .metric("min_distance_m", "m", MetricGoal::kNone, "smallest distance to the goal")
      .metric("last_distance_m", "m", MetricGoal::kNone, "the last distance to the goal");
}

void GoalDistance::process(ProcessContext& ctx) {
  const Points3D& in = ctx.require(kPoints);
  ++calls_;
  if (in.frame != params_.frame)
    VP_THROW("the points are in frame '" << in.frame << "', the goal in '" << params_.frame
                                         << "' (move them with geometry.transform first)");
  const cv::Point3d* target = point_with_id(in, params_.id);
  if (!target) return;
  const double dx = target->x - params_.goal_m[0], dy = target->y - params_.goal_m[1];
  const double dz = params_.planar ? 0.0 : target->z - params_.goal_m[2];
  const double distance = std::sqrt(dx * dx + dy * dy + dz * dz);
  ++measured_;
  last_distance_ = distance;
  if (!(distance >= min_distance_)) min_distance_ = distance;  // NaN at first
  ctx.put(kDistance, Scalar{distance, "m"});
}

Metrics GoalDistance::metrics() const {
  Metrics m;
  m.values["calls_count"] = static_cast<double>(calls_);
  m.values["measured_count"] = static_cast<double>(measured_);
  m.values["min_distance_m"] = min_distance_;
  m.values["last_distance_m"] = last_distance_;
  return m;
}

}  // namespace visionpipe::geometry
