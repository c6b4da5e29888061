// geometry.odometry_fusion — wheel odometry corrected by absolute position fixes (the ceiling
// camera's), so that the robot has a position at the odometry's rate, between the fixes and while
// the mark is hidden: the service-robot paper's "dead-reckoning as a supplementary method".
//
// Purpose: odometry is smooth and fast but starts at an unknown place and drifts; the fixes are
//          absolute but come at the camera's rate and stop when the mark is out of view. The stage
//          keeps the planar transform odometry -> target_frame (a heading offset and a shift, as
//          ROS's map -> odom correction does): the heading offset is the least-squares rigid fit
//          (2-D Procrustes: centroids, then the angle of the cross-covariance) of the last
//          `window` pairs (odometry position at the fix's timestamp, fix position), refitted at
//          each fix once the pairs' odometry positions spread over min_spread_m (RMS from their
//          centre; before that it is 0, after, the last fitted value); the shift then puts the
//          newest pair's odometry position on its fix. Every odometry sample is put through the
//          latest transform: position = R p_odom + t, so between fixes and while the mark is
//          hidden the position follows the odometry from the last fix, turned by the heading
//          offset. A fix older than the odometry history (history_s) is dropped and counted.
//          Nothing is emitted before the first fix (the start is unknown).
// Inputs:  odometry (transform body -> odometry frame, exact: one call per sample); fixes
//          (points3d in target_frame, between: the fixes since the previous call; the point with
//          id fix_id, or the first when fix_id is -1; empty packets are frames without a fix).
// Output:  position (points3d, target_frame, one point, id `id`, z = the last fix's z: the fixes'
//          height); pose (transform body -> target_frame: the odometry pose corrected).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe geometry.odometry_fusion`.
// Errors:  process: fixes in another frame than target_frame, an odometry pose whose frames change
//          during the run (names the frame).
//
//   - id: fuse
//     stage: geometry.odometry_fusion
//     params: {target_frame: world, fix_id: 2, id: 2}
//     inputs: {odometry: odometry.pose, fixes: locate.points}
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

#include "planar_fit.hpp"

namespace visionpipe::geometry {

class OdometryFusion final : public Stage {
 public:
  static constexpr std::string_view kName = "geometry.odometry_fusion";
  static constexpr std::string_view kSummary =
      "wheel odometry corrected by absolute position fixes (planar rigid fit over a window), at the odometry's rate";
  static constexpr InputPort<RigidTransform> kOdometry{"odometry", "odometry pose, body -> odometry frame"};
  static constexpr InputPort<Points3D> kFixes{
      .name = "fixes", .doc = "absolute positions in target_frame since the previous call (ceiling camera)",
      .required = false, .policy = InputPolicy::between()};
  static constexpr OutputPort<Points3D> kPosition{"position", "the robot's position in target_frame"};
  static constexpr OutputPort<RigidTransform> kPose{"pose", "the corrected pose, body -> target_frame"};

  struct Params {
    std::string target_frame;
    int fix_id = -1;
    int id = 0;
    int window = 20;
    double min_spread_m = 0.1;
    double history_s = 10.0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kOdometry).input(kFixes).output(kPosition).output(kPose)
        .metric("frames_count", "count", MetricGoal::kNone, "odometry samples processed")
        .metric("positions_count", "count", MetricGoal::kNone, "positions emitted (after the first fix)")
        .metric("fixes_used_count", "count", MetricGoal::kNone, "fixes that joined the fit")
        .metric("fixes_too_old_count", "count", MetricGoal::kNone, "fixes older than the odometry history, dropped")
        .metric("longest_gap_s", "s", MetricGoal::kNone, "longest time a position rested on odometry alone since a fix")
        .metric("heading_offset_deg", "deg", MetricGoal::kNone, "the fitted heading of the odometry frame in target_frame");
  }
  explicit OdometryFusion(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;


 private:
  struct OdometrySample {
    std::int64_t timestamp_ns;
    cv::Vec2d position;
  };
  std::optional<cv::Vec2d> odometry_at(std::int64_t timestamp_ns) const;
  void add_fix(const cv::Vec2d& odometry, const cv::Point3d& fix);

  Params params_;
  std::deque<OdometrySample> history_;
  std::deque<cv::Vec2d> fit_from_, fit_to_;
  PlanarTransform correction_;
  std::optional<double> fix_z_;
  std::int64_t last_fix_ns_ = 0;
  std::string odometry_frames_;
  std::uint64_t frames_ = 0, positions_ = 0, fixes_used_ = 0, fixes_too_old_ = 0;
  double longest_gap_s_ = 0;
};

}  // namespace visionpipe::geometry
