// sim.odometry — wheel odometry of a sim scene's robot at its own rate: the rig's true planar
// motion, with a scale error and noise that grow with the distance driven, integrated from zero.
//
// Purpose: the dead-reckoning stream the service-robot paper fuses with its ceiling camera. The
//          scene file's rig trajectory (the one sim.scene renders) is sampled at rate_hz; each
//          step's true motion in the body frame (forward dx, left dy, turn dyaw, the planar part
//          of body_k^-1 body_k+1) is corrupted as wheel encoders are: the lengths scaled by
//          1 + scale_error + N(0, distance_noise), the turn plus N(0, yaw_noise_deg_per_m *
//          step length); a robot that stands still reads no motion. The steps are integrated
//          into the odometry pose body -> `frame`, which starts at the identity (the robot does
//          not know where it starts) and drifts from the truth with distance. Noise from
//          mt19937_64 seeded with `seed` (seeded_gaussian.hpp): one seed, the same stream on
//          every machine. A timed source: sample j is stamped j / rate_hz seconds (at 50 Hz beside
//          a 10 Hz scene, every fifth sample shares an image's timestamp), up to the scene's last
//          frame.
// Random start: start_jitter_m and start_yaw_jitter_deg move the rig's first waypoint as
//          sim.scene's do (start_jitter.hpp), drawn from `seed`: give both stages the same seed (as
//          `sweep --repeat` does, setting every `seed` alike) and they drive the same path.
// Output:  pose  transform  body -> `frame` (from_frame body_frame, to_frame frame).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe sim.odometry`.
// Errors:  open: the scene file (as sim.scene reports it); a start jitter on a rig without waypoints.
//
//   - id: odometry
//     stage: sim.odometry
//     params: {scene: ../../share/scenes/service_robot.yaml, rate_hz: 50}
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

#include "scene.hpp"
#include "start_jitter.hpp"

namespace visionpipe::sim {

class OdometryStage final : public Stage {
 public:
  static constexpr std::string_view kName = "sim.odometry";
  static constexpr std::string_view kSummary =
      "timed wheel odometry of a sim scene's robot: true planar steps with scale error and noise, integrated";
  static constexpr OutputPort<RigidTransform> kPose{"pose", "odometry pose, body -> odometry frame"};

  struct Params {
    std::string scene;
    double rate_hz = 50.0;
    double scale_error = 0.02;
    double distance_noise = 0.01;
    double yaw_noise_deg_per_m = 1.0;
    int seed = 1;
    std::string frame = "odom";
    std::string body_frame = "body";
    std::vector<double> start_jitter_m = {0, 0, 0};  // start_jitter.hpp
    double start_yaw_jitter_deg = 0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.output(kPose).timed_source()
        .metric("frames_count", "count", MetricGoal::kNone, "odometry samples emitted")
        .metric("distance_m", "m", MetricGoal::kNone, "true distance driven")
        .metric("final_drift_mm", "mm", MetricGoal::kNone,
                "distance between the odometry's and the truth's displacement from the start, at the last sample");
  }
  explicit OdometryStage(const Params& params) : params_(params), random_(static_cast<std::uint64_t>(params.seed)) {}

  void open(const OpenContext& ctx) override;
  std::optional<std::int64_t> next_timestamp_ns() override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  struct Planar {
    double x = 0, y = 0, yaw = 0;
  };
  Planar truth_at(std::uint64_t sample) const;

  Params params_;
  Scene scene_;
  std::mt19937_64 random_;
  std::uint64_t samples_ = 0, last_sample_ = 0;
  Planar odometry_, previous_truth_, first_truth_;
  double distance_m_ = 0, final_drift_mm_ = 0;
};

}  // namespace visionpipe::sim
