// imu.attitude — the attitude (roll, pitch, yaw) of an IMU from its gyroscope and accelerometer,
// one estimate per trigger packet (e.g. per camera image), with a complementary filter.
//
// Purpose: the IMU samples since the previous trigger arrive as a batch (input `imu`, policy
//          `between`); the filter runs through them in time order and the attitude after the last
//          one is emitted for the trigger (so it is at most one IMU period older than the trigger).
// Filter:  the orientation R (IMU -> world; world z up, gravity -z) is initialised from the mean
//          specific force of the first init_samples samples, which must be taken at rest: roll =
//          atan2(f_y, f_z), pitch = atan2(-f_x, sqrt(f_y^2 + f_z^2)), yaw = initial_yaw_deg.
//          Then per sample, dt = its timestamp minus the previous one:
//            1. gyro: R <- R exp((w - gyro_bias) dt), w the mean of this and the previous rate;
//            2. accelerometer: when | |f| - g | <= accel_tolerance (the IMU is not accelerating
//               much), R is turned towards the attitude whose gravity direction the accelerometer
//               measures, by the fraction dt / (time_constant_s + dt) of the angle between the two:
//               the gyro is trusted over periods shorter than time_constant_s, the accelerometer
//               over longer ones. Yaw is not observable from gravity: it is the gyro's alone, and
//               drifts with any uncorrected gyro bias.
//          Roll, pitch and yaw are Z-Y-X (R = Rz(yaw) Ry(pitch) Rx(roll)), as types.hpp defines them.
// Ports:   imu (imu, between): the samples; the timestamps are the packets' own (ns).
//          at (any type, exact): the trigger; one call, one attitude per trigger packet.
//          attitude (imu): roll/pitch/yaw set; angular_velocity = the last rate minus gyro_bias,
//          linear_acceleration = the last specific force, frame = the samples' frame.
//          orientation (transform): rotation from the IMU frame (the samples' frame name, which
//          must be set) to `world_frame`, translation 0: a dynamic edge of the frame tree
//          (geometry.transform's transforms input). With `planar`, its yaw only (Rz(yaw): roll =
//          pitch = 0, the cooperative paper's Assumption I, which a tilting robot pays for).
//          Calls before the filter is initialised emit nothing (counted: uninitialised_count).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe imu.attitude`.
// Errors:  process: a sample whose timestamp is not after the previous one (names both, and the
//          frame); a sample naming no frame; a specific force of (near) zero length during initialisation (no gravity: not at rest).
//
//   - id: attitude
//     stage: imu.attitude
//     params: {time_constant_s: 2}
//     inputs: {imu: {from: euroc.imu, policy: between}, at: euroc.image0}
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::imu {

class Attitude final : public Stage {
 public:
  static constexpr std::string_view kName = "imu.attitude";
  static constexpr std::string_view kSummary =
      "roll, pitch and yaw of an IMU per trigger (e.g. per image), complementary filter of gyro and accelerometer";
  static constexpr InputPort<ImuSample> kImu{.name = "imu",
                                             .doc = "IMU samples since the previous trigger, oldest first",
                                             .required = false,
                                             .policy = InputPolicy::between()};
  static constexpr AnyInputPort kAt{"at", "trigger: one attitude per packet (e.g. a camera image)"};
  static constexpr OutputPort<ImuSample> kAttitude{"attitude", "the IMU's roll, pitch and yaw, last rate and force"};
  static constexpr OutputPort<RigidTransform> kOrientation{"orientation", "rotation IMU -> world"};

  struct Params {
    double time_constant_s = 1.0;
    double accel_tolerance = 1.0;
    int init_samples = 10;
    double initial_yaw_deg = 0.0;
    std::vector<double> gyro_bias = {0.0, 0.0, 0.0};
    double gravity = 9.80665;
    std::string world_frame = "world";
    bool planar = false;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kImu).input(kAt).output(kAttitude).output(kOrientation)
        .metric("samples_count", "count", MetricGoal::kNone, "IMU samples filtered (initialisation included)")
        .metric("attitudes_count", "count", MetricGoal::kNone, "attitudes emitted")
        .metric("uninitialised_count", "count", MetricGoal::kNone, "triggers before the filter was initialised (nothing emitted)")
        .metric("accel_rejected_count", "count", MetricGoal::kNone, "samples whose specific force was too far from g to correct the tilt")
        .metric("final_roll_deg", "deg", MetricGoal::kNone, "roll after the last sample")
        .metric("final_pitch_deg", "deg", MetricGoal::kNone, "pitch after the last sample")
        .metric("final_yaw_deg", "deg", MetricGoal::kNone, "yaw after the last sample");
  }
  explicit Attitude(const Params& params)
      : params_(params), gyro_bias_(params.gyro_bias.at(0), params.gyro_bias.at(1), params.gyro_bias.at(2)) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  void initialise_with(const ImuSample& sample);
  void filter(const ImuSample& sample, double dt_s);

  Params params_;
  cv::Vec3d gyro_bias_{0, 0, 0};
  std::optional<cv::Matx33d> orientation_;  // IMU -> world, once initialised
  cv::Vec3d init_force_sum_{0, 0, 0};
  int init_count_ = 0;
  std::optional<std::int64_t> last_timestamp_ns_;
  cv::Vec3d last_rate_{0, 0, 0};
  cv::Vec3d last_force_{0, 0, 0};
  std::string frame_;
  std::uint64_t samples_ = 0, attitudes_ = 0, uninitialised_ = 0, rejected_ = 0;
};

}  // namespace visionpipe::imu
