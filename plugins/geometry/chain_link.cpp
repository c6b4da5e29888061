#include "chain_link.hpp"

#include <cmath>
#include <optional>

#include "targets.hpp"

namespace visionpipe::geometry {

namespace {

constexpr double kRadiansPerDegree = 3.14159265358979323846 / 180.0;

// [d]x: the matrix of the cross product d x v.
cv::Matx33d cross_matrix(const cv::Vec3d& d) { return {0, -d[2], d[1], d[2], 0, -d[0], -d[1], d[0], 0}; }

}  // namespace

void ChainLink::Params::declare(ParamBinder<Params>& b) {
  b.field("target_frame", &Params::target_frame, "the reference frame (robot 1's world) the outputs are in")
      .check(checks::non_empty())
      .frame_name();
  b.field("body_frame", &Params::body_frame, "this robot's body frame: its origin is the point the observer measured")
      .required()
      .check(checks::non_empty())
      .frame_name();
  b.field("observer_id", &Params::observer_id, "id of this robot's point in `observer` (its object index)").range(0, 1e9);
  b.field("attitude_sigma_deg", &Params::attitude_sigma_deg,
          "standard deviation of each attitude angle, for the output's covariance; 0 = the attitude is taken as exact")
      .range(0, 180)
      .unit("deg");
  b.field("known_position_m", &Params::known_position_m,
          "the robot's known place in target_frame (x, y, z: the master), in place of `observer`; empty = measured")
      .unit("m")
      .range(-1e6, 1e6);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (!p.known_position_m.empty() && p.known_position_m.size() != 3)
      issues.push_back({"known_position_m", "must be empty or hold 3 elements (x, y, z)"});
    if (!p.body_frame.empty() && p.body_frame == p.target_frame)
      issues.push_back({"body_frame", "must differ from target_frame ('" + p.target_frame + "')"});
  });
}

Contract ChainLink::contract() {
  return Contract{}
      .input(kObserver)
      .input(kOrientation)
      .input(kPoints)
      .output(kPointsOut)
      .output(kPose)
      .metric("calls_count", "count", MetricGoal::kNone, "calls")
      .metric("linked_count", "count", MetricGoal::kNone, "calls with this robot's position: a pose and points emitted")
      .metric("points_count", "count", MetricGoal::kNone, "points moved to target_frame")
      .metric("no_observer_count", "count", MetricGoal::kNone,
              "calls whose observer packet held no point with observer_id: nothing emitted");
}

void ChainLink::open(const OpenContext& ctx) {
  tree_ = ctx.frames();
  calls_ = linked_ = points_ = no_observer_ = 0;
}

void ChainLink::process(ProcessContext& ctx) {
  ++calls_;
  const auto observer_packet = ctx.get(kObserver);
  const bool known = !params_.known_position_m.empty();
  if (known && observer_packet)
    VP_THROW("both known_position_m and an observer packet place this robot: connect `observer` or set known_position_m");
  if (!known && !observer_packet)
    VP_THROW("no observer packet for this call and no known_position_m: the robot's place is unknown");
  const RigidTransform& orientation = ctx.require(kOrientation);
  const Points3D& measured = ctx.require(kPoints);
  if (observer_packet && observer_packet->frame != params_.target_frame)
    VP_THROW("the observer's points are in frame '" << observer_packet->frame << "', not target_frame '"
                                                    << params_.target_frame << "' (move them with geometry.transform first)");
  if (orientation.to_frame != params_.target_frame)
    VP_THROW("the orientation is into frame '" << orientation.to_frame << "', not target_frame '" << params_.target_frame << "'");
  if (measured.frame.empty()) VP_THROW("the points name no frame (the stage that made them must set it)");

  // This robot's place, and its covariance when the observer gave one (a known place has none).
  cv::Vec3d position;
  const cv::Matx33d* position_covariance = nullptr;
  if (known) {
    position = {params_.known_position_m[0], params_.known_position_m[1], params_.known_position_m[2]};
  } else {
    const std::optional<size_t> self = index_with_id(*observer_packet, params_.observer_id);
    if (!self) {
      ++no_observer_;
      return;
    }
    const cv::Point3d& p = observer_packet->points[*self];
    position = {p.x, p.y, p.z};
    if (*self < observer_packet->covariance.size()) position_covariance = &observer_packet->covariance[*self];
  }

  // The body's rotation: the IMU's, carried over the static edge IMU <-> body (none when the IMU
  // is the body frame). Only static edges may join them: this stage sets the body's dynamic one.
  tree_.clear_dynamic();
  RigidTransform body_to_imu;
  try {
    body_to_imu = tree_.lookup(orientation.from_frame, params_.body_frame, 0);
  } catch (const Error& e) {
    VP_THROW("the orientation is of frame '" << orientation.from_frame << "', which the frame tree does not join to body_frame '"
                                             << params_.body_frame << "' by static edges: " << e.what());
  }
  RigidTransform pose;
  pose.rotation = orientation.rotation * body_to_imu.rotation;
  pose.translation = position;
  pose.from_frame = params_.body_frame;
  pose.to_frame = params_.target_frame;
  tree_.set_dynamic(pose, ctx.timestamp_ns(), "geometry.chain_link's pose");
  const RigidTransform to_target = tree_.lookup(params_.target_frame, measured.frame, ctx.timestamp_ns());

  const double sigma = params_.attitude_sigma_deg * kRadiansPerDegree;
  const bool with_covariance = !measured.covariance.empty() || sigma > 0 || position_covariance;
  Points3D out;
  out.frame = params_.target_frame;
  out.ids = measured.ids;
  for (size_t k = 0; k < measured.points.size(); ++k) {
    const cv::Point3d p = to_target.apply(measured.points[k]);
    out.points.push_back(p);
    if (!with_covariance) continue;
    cv::Matx33d c = cv::Matx33d::zeros();
    if (k < measured.covariance.size()) c += to_target.rotation * measured.covariance[k] * to_target.rotation.t();
    if (position_covariance) c += *position_covariance;
    const cv::Matx33d d = cross_matrix(cv::Vec3d(p.x, p.y, p.z) - position);
    c += (sigma * sigma) * (d * d.t());
    out.covariance.push_back(c);
  }
  ++linked_;
  points_ += out.points.size();
  ctx.put(kPointsOut, std::move(out));
  ctx.put(kPose, pose);
}

Metrics ChainLink::metrics() const {
  Metrics m;
  m.values["calls_count"] = static_cast<double>(calls_);
  m.values["linked_count"] = static_cast<double>(linked_);
  m.values["points_count"] = static_cast<double>(points_);
  m.values["no_observer_count"] = static_cast<double>(no_observer_);
  return m;
}

}  // namespace visionpipe::geometry
