#include "attitude.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace visionpipe::imu {

namespace {

constexpr double kRadiansPerDegree = M_PI / 180.0;
constexpr double kNanosecondsPerSecond = 1e9;
// Below this length (m/s^2) a specific force has no direction worth trusting.
constexpr double kSmallestForce = 1e-6;

// Z-Y-X angles of R = Rz(yaw) Ry(pitch) Rx(roll).
cv::Vec3d roll_pitch_yaw(const cv::Matx33d& r) {
  return {std::atan2(r(2, 1), r(2, 2)), std::asin(std::clamp(-r(2, 0), -1.0, 1.0)), std::atan2(r(1, 0), r(0, 0))};
}

cv::Matx33d from_roll_pitch_yaw(double roll, double pitch, double yaw) {
  return detail::rotation_exp({0, 0, yaw}) * detail::rotation_exp({0, pitch, 0}) * detail::rotation_exp({roll, 0, 0});
}

}  // namespace

void Attitude::Params::declare(ParamBinder<Params>& b) {
  b.field("time_constant_s", &Params::time_constant_s,
          "complementary filter crossover: the gyro is trusted over shorter periods, the accelerometer's "
          "gravity direction over longer ones")
      .range(1e-3, 1e6)
      .unit("s");
  b.field("accel_tolerance", &Params::accel_tolerance,
          "a sample corrects the tilt only when its specific force is within this of g (not accelerating)")
      .range(0, 1e3)
      .unit("m/s^2");
  b.field("init_samples", &Params::init_samples,
          "samples, taken at rest, whose mean specific force gives the initial roll and pitch")
      .range(1, 100000);
  b.field("world_frame", &Params::world_frame, "frame the orientation output is expressed in (its to_frame)")
      .check(checks::non_empty());
  b.field("initial_yaw_deg", &Params::initial_yaw_deg, "yaw at initialisation (gravity does not give it)")
      .range(-180, 180)
      .unit("deg");
  b.field("gyro_bias", &Params::gyro_bias, "gyroscope bias subtracted from every rate (x, y, z)")
      .unit("rad/s")
      .check(checks::list_size(3));
  b.field("gravity", &Params::gravity, "magnitude of gravity").range(0.1, 100).unit("m/s^2");
  b.field("planar", &Params::planar,
          "the orientation output keeps the yaw only (roll = pitch = 0, a robot taken as level)");
}

void Attitude::initialise_with(const ImuSample& sample) {
  init_force_sum_ += sample.linear_acceleration;
  if (++init_count_ < params_.init_samples) return;
  const cv::Vec3d f = init_force_sum_ * (1.0 / init_count_);
  if (cv::norm(f) < kSmallestForce)
    VP_THROW("the mean specific force of the first " << init_count_
                                                     << " samples is zero: the IMU measures no gravity, so it "
                                                        "is not at rest and roll and pitch cannot be initialised");
  const double roll = std::atan2(f[1], f[2]);
  const double pitch = std::atan2(-f[0], std::hypot(f[1], f[2]));
  orientation_ = from_roll_pitch_yaw(roll, pitch, params_.initial_yaw_deg * kRadiansPerDegree);
}

void Attitude::filter(const ImuSample& sample, double dt_s) {
  cv::Matx33d& r = *orientation_;
  const cv::Vec3d rate = 0.5 * (sample.angular_velocity + last_rate_) - gyro_bias_;
  r = r * detail::rotation_exp(rate * dt_s);

  const cv::Vec3d& f = sample.linear_acceleration;
  const double length = cv::norm(f);
  if (length < kSmallestForce || std::abs(length - params_.gravity) > params_.accel_tolerance) {
    ++rejected_;
    return;
  }
  // The measured "up" in the world frame, turned part of the way onto the world's z axis.
  const cv::Vec3d up = r * (f * (1.0 / length));
  const cv::Vec3d axis = up.cross(cv::Vec3d(0, 0, 1));
  const double sin_angle = cv::norm(axis);
  if (sin_angle < 1e-15) return;  // already level (or upside down: the gyro decides)
  const double angle = std::atan2(sin_angle, up[2]);
  const double fraction = dt_s / (params_.time_constant_s + dt_s);
  r = detail::rotation_exp(axis * (fraction * angle / sin_angle)) * r;
}

void Attitude::process(ProcessContext& ctx) {
  for (const Packet& packet : ctx.packets(kImu.name)) {
    const ImuSample& sample = *packet.as<ImuSample>();
    const std::int64_t t = packet.timestamp_ns();
    if (last_timestamp_ns_ && t <= *last_timestamp_ns_)
      VP_THROW("frame " << ctx.frame_index() << ": IMU sample at " << t << " ns is not after the previous one at "
                        << *last_timestamp_ns_ << " ns (samples must be in increasing time order)");
    if (sample.frame.empty())
      VP_THROW("frame " << ctx.frame_index() << ": the IMU sample at " << t << " ns names no sensor frame (ImuSample::frame), "
                        << "so its orientation '' -> '" << params_.world_frame << "' would name none; the stage that made it must set it");
    ++samples_;
    if (frame_.empty()) frame_ = sample.frame;
    if (!orientation_) initialise_with(sample);
    else filter(sample, static_cast<double>(t - *last_timestamp_ns_) / kNanosecondsPerSecond);
    last_timestamp_ns_ = t;
    last_rate_ = sample.angular_velocity;
    last_force_ = sample.linear_acceleration;
  }
  if (!orientation_) {
    ++uninitialised_;
    return;
  }
  const cv::Vec3d rpy = roll_pitch_yaw(*orientation_);
  ImuSample attitude;
  attitude.roll = rpy[0];
  attitude.pitch = rpy[1];
  attitude.yaw = rpy[2];
  attitude.angular_velocity = last_rate_ - gyro_bias_;
  attitude.linear_acceleration = last_force_;
  attitude.frame = frame_;
  ctx.put(kAttitude, std::move(attitude));
  const cv::Matx33d rotation = params_.planar ? rotation_from_rpy(0, 0, rpy[2]) : *orientation_;
  ctx.put(kOrientation, RigidTransform{rotation, {0, 0, 0}, frame_, params_.world_frame});
  ++attitudes_;
}

Metrics Attitude::metrics() const {
  Metrics m;
  m.values["samples_count"] = static_cast<double>(samples_);
  m.values["attitudes_count"] = static_cast<double>(attitudes_);
  m.values["uninitialised_count"] = static_cast<double>(uninitialised_);
  m.values["accel_rejected_count"] = static_cast<double>(rejected_);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const cv::Vec3d rpy = orientation_ ? roll_pitch_yaw(*orientation_) / kRadiansPerDegree : cv::Vec3d(nan, nan, nan);
  m.values["final_roll_deg"] = rpy[0];
  m.values["final_pitch_deg"] = rpy[1];
  m.values["final_yaw_deg"] = rpy[2];
  return m;
}

}  // namespace visionpipe::imu
