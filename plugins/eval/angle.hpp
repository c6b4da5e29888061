// eval.angle — accuracy of an estimated angle about the vertical against the true orientation of
// an object, modulo the angle's period (the service-robot paper's object angle).
//
// Purpose: per frame, the estimate (a scalar in deg, e.g. geometry.object_angle's) is compared
//          with the yaw of the truth transform (object -> frame: the angle of the object's x axis
//          about the frame's z axis, x -> y; sim.scene's target_pose_body.k) plus truth_offset_deg,
//          both taken modulo period_deg, the error wrapped into [-period/2, period/2). A
//          rectangle's edges measured mod 90 are scored mod 90. A frame whose truth has no estimate
//          counts as missed (the estimate is optional); the error statistics are NaN (null in
//          metrics.json) when nothing was scored.
// Per-frame metrics packet: matched_count (0/1), and, when matched, error_deg (signed).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe eval.angle`.
// Final metrics: frames_count, matched_count, missed_count; mean_error_deg (mean absolute error),
//          max_error_deg, rmse_deg, mean_signed_error_deg (the bias).
// Errors:  validate: period_deg out of (0, 360]. process (names the frame): an estimate whose unit is
//          set and not deg, a truth naming another frame than `frame` (when set), a truth whose
//          object is tilted so far (more than max_tilt_deg) that an angle about z means nothing.
//
//   - id: angle_error
//     stage: eval.angle
//     params: {period_deg: 90, frame: body}
//     inputs: {estimate: plate_angle.angle, truth: scene.target_pose_body.8}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::eval {

class AngleEval final : public Stage {
 public:
  static constexpr std::string_view kName = "eval.angle";
  static constexpr std::string_view kSummary =
      "error of an estimated angle about the vertical against an object's true orientation, modulo a period";
  static constexpr InputPort<Scalar> kEstimate{"estimate", "estimated angle (deg)", false};
  static constexpr InputPort<RigidTransform> kTruth{"truth", "the object's true pose, object -> frame"};
  static constexpr OutputPort<Metrics> kMetrics{"metrics", "this frame's error"};

  struct Params {
    double period_deg = 360;
    double truth_offset_deg = 0;
    std::string frame;
    double max_tilt_deg = 30;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kEstimate).input(kTruth).output(kMetrics)
        .metric("frames_count", "count", MetricGoal::kNone, "frames with a truth")
        .metric("matched_count", "count", MetricGoal::kNone, "frames with an estimate scored")
        .metric("missed_count", "count", MetricGoal::kNone, "frames with a truth but no estimate")
        .metric("mean_error_deg", "deg", MetricGoal::kLower, "mean absolute angle error, modulo the period")
        .metric("max_error_deg", "deg", MetricGoal::kLower, "largest absolute angle error")
        .metric("rmse_deg", "deg", MetricGoal::kLower, "root mean square angle error")
        .metric("mean_signed_error_deg", "deg", MetricGoal::kNone, "mean signed error estimate - truth: a bias, either sign");
  }
  explicit AngleEval(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // estimate - truth wrapped into [-period/2, period/2) (exposed for tests).
  static double wrapped_error_deg(double estimate_deg, double truth_deg, double period_deg);

 private:
  Params params_;
  std::vector<double> errors_deg_;
  std::uint64_t frames_ = 0, missed_ = 0;
};

}  // namespace visionpipe::eval
