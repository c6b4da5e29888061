#include "odometry_stage.hpp"

#include <cmath>

#include "seeded_gaussian.hpp"

namespace visionpipe::sim {

void OdometryStage::Params::declare(ParamBinder<Params>& b) {
  b.field("scene", &Params::scene, "scene file whose rig trajectory the robot drives (sim.scene's)").path().required();
  b.field("rate_hz", &Params::rate_hz, "odometry samples per second: sample j is stamped j / rate_hz")
      .unit("Hz").range(0.1, 10000);
  b.field("scale_error", &Params::scale_error,
          "systematic error of the wheel radius: every step's length times 1 + this").range(-0.5, 0.5);
  b.field("distance_noise", &Params::distance_noise,
          "standard deviation of each step's relative length error").range(0, 1);
  b.field("yaw_noise_deg_per_m", &Params::yaw_noise_deg_per_m,
          "standard deviation of the heading error per metre of a step").unit("deg").range(0, 90);
  b.field("seed", &Params::seed, "seed of the noise and of the random start: one seed, the same stream").range(0, 2147483647);
  declare_start_jitter(b);
  b.field("frame", &Params::frame, "the odometry frame the pose is given in").check(checks::non_empty());
  b.field("body_frame", &Params::body_frame, "the robot's frame").check(checks::non_empty());
}

void OdometryStage::open(const OpenContext&) {
  scene_ = load_scene(params_.scene);
  jitter_rig_start(scene_, params_.start_jitter_m, params_.start_yaw_jitter_deg, params_.seed, params_.scene);
  const double duration_s = (scene_.frames - 1) / scene_.fps;
  last_sample_ = static_cast<std::uint64_t>(std::floor(duration_s * params_.rate_hz + 1e-9));
  samples_ = 0;
  odometry_ = {};
  distance_m_ = final_drift_mm_ = 0;
  random_.seed(static_cast<std::uint64_t>(params_.seed));
}

OdometryStage::Planar OdometryStage::truth_at(std::uint64_t sample) const {
  const double frame = static_cast<double>(sample) / params_.rate_hz * scene_.fps;
  const Pose pose = evaluate(scene_.rig_trajectory, frame, scene_.fps, scene_.seed);
  return {pose.translation.x, pose.translation.y, std::atan2(pose.rotation.m[3], pose.rotation.m[0])};
}

std::optional<std::int64_t> OdometryStage::next_timestamp_ns() {
  if (samples_ > last_sample_) return std::nullopt;
  return static_cast<std::int64_t>(std::llround(static_cast<double>(samples_) / params_.rate_hz * 1e9));
}

void OdometryStage::process(ProcessContext& ctx) {
  const std::optional<std::int64_t> now = next_timestamp_ns();
  if (!now) {
    ctx.end_of_stream();
    return;
  }
  ctx.set_timestamp_ns(*now);
  const Planar truth = truth_at(samples_);
  if (samples_ == 0) {
    first_truth_ = truth;
  } else {
    // The true step in the previous body frame, then what the encoders make of it.
    const double wx = truth.x - previous_truth_.x, wy = truth.y - previous_truth_.y;
    const double c = std::cos(previous_truth_.yaw), s = std::sin(previous_truth_.yaw);
    const double forward = c * wx + s * wy, left = -s * wx + c * wy;
    const double turn = std::remainder(truth.yaw - previous_truth_.yaw, 2 * M_PI);
    const double length = std::hypot(forward, left);
    distance_m_ += length;
    double scale = 1.0 + params_.scale_error;
    double turn_noise = 0;
    if (length > 0) {
      scale += params_.distance_noise * seeded_gaussian(random_);
      turn_noise = params_.yaw_noise_deg_per_m * M_PI / 180 * length * seeded_gaussian(random_);
    }
    const double oc = std::cos(odometry_.yaw), os = std::sin(odometry_.yaw);
    odometry_.x += scale * (oc * forward - os * left);
    odometry_.y += scale * (os * forward + oc * left);
    odometry_.yaw += turn + turn_noise;
  }
  previous_truth_ = truth;
  // Drift: the odometry's displacement against the truth's, both in the start's body frame.
  const double c0 = std::cos(first_truth_.yaw), s0 = std::sin(first_truth_.yaw);
  const double tx = truth.x - first_truth_.x, ty = truth.y - first_truth_.y;
  final_drift_mm_ = 1000 * std::hypot(c0 * tx + s0 * ty - odometry_.x, -s0 * tx + c0 * ty - odometry_.y);

  RigidTransform pose;
  pose.from_frame = params_.body_frame;
  pose.to_frame = params_.frame;
  const double c = std::cos(odometry_.yaw), s = std::sin(odometry_.yaw);
  pose.rotation = cv::Matx33d(c, -s, 0, s, c, 0, 0, 0, 1);
  pose.translation = {odometry_.x, odometry_.y, 0};
  ctx.put(kPose, std::move(pose));
  ++samples_;
}

Metrics OdometryStage::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(samples_);
  m.values["distance_m"] = distance_m_;
  m.values["final_drift_mm"] = final_drift_mm_;
  return m;
}

}  // namespace visionpipe::sim
