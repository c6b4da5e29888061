// eval.trajectory — absolute trajectory error (ATE) and relative pose error (RPE) of an estimated
// pose stream against ground truth, as evo (Grupp 2017) and the TUM RGB-D benchmark define them.
//
// Purpose: each call pairs one estimated pose (body -> world, RigidTransform) with the ground-truth
//          pose the executor matched to its timestamp (input policy `interpolate` by default: the
//          truth packets just before and after, blended along the geodesic; a pipeline may set
//          `nearest` or, in a lockstep pipeline, `exact`). At close() the whole run is aligned and
//          scored:
//            alignment  none   the estimate as it is;
//                       se3    the rotation and translation that bring the estimated positions
//                              closest to the true ones in least squares (Umeyama 1991);
//                       sim3   the same with a scale (Umeyama 1991, for monocular estimates);
//                       scale  only the Sim(3) scale (evo's --correct_scale without --align).
//                       The alignment is fitted on the first align_frames matched poses (0 = all).
//            ATE        per pose, |t_aligned - t_truth| (metres, the translation part), and the
//                       angle of R_truth^-1 R_aligned (degrees, the rotation part);
//            tilt       per pose, the angle between the world's z axis as the aligned estimate and
//                       as the truth see it in the body frame: the roll/pitch error, blind to yaw
//                       (for gravity-aligned worlds, z up, as sim.scene's and EuRoC's);
//            RPE        per pair (i, i + delta) of matched poses, E = (Q_i^-1 Q_i+d)^-1 (P_i^-1 P_i+d)
//                       with P the aligned estimate and Q the truth: |translation(E)| in metres and
//                       the angle of rotation(E) in degrees.
// Output:  output_path (optional): a per-pose CSV written atomically at close(): frame_index,
//          timestamp_ns, the aligned estimate and the truth positions, ate_m, ate_rot_deg, tilt_deg,
//          and the RPE of the pair starting at that pose (empty where none does).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe eval.trajectory`.
// Final metrics: matched_count, rpe_pairs_count, alignment_scale (1 unless sim3/scale),
//          ate_{rmse,mean,median,std,min,max}_m, ate_rot_{rmse,max}_deg, tilt_{rmse,max}_deg,
//          rpe_trans_{rmse,mean,max}_m,
//          rpe_rot_{rmse,mean,max}_deg. Statistics are NaN (null in metrics.json) when nothing was
//          matched (RPE: no pair `delta` apart), never 0.
// Errors:  open: output_path is the run's metrics.json or timing.json; close: an alignment other
//          than none with fewer than 3 poses to fit on (it is not determined), or a sim3/scale fit
//          whose estimated positions do not spread (all equal: no scale); the CSV cannot be written.
//
//   - id: ate
//     stage: eval.trajectory
//     params: {alignment: se3, delta: 1, output_path: trajectory_errors.csv}
//     inputs: {estimate: odometry.pose, truth: {from: groundtruth.pose, policy: interpolate, tolerance_ms: 20}}
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::eval {

class Trajectory final : public Stage {
 public:
  static constexpr std::string_view kName = "eval.trajectory";
  static constexpr std::string_view kSummary =
      "absolute trajectory and relative pose error (ATE, RPE) of estimated poses against ground truth, "
      "aligned by none, SE(3), Sim(3) or scale";
  // 20 ms: a 50 Hz or faster ground truth has a packet on each side of every estimate.
  static constexpr std::int64_t kDefaultTruthToleranceNs = 20'000'000;
  static constexpr InputPort<RigidTransform> kEstimate{"estimate", "estimated pose, body -> world"};
  static constexpr InputPort<RigidTransform> kTruth{
      .name = "truth",
      .doc = "ground-truth pose, body -> world, interpolated to the estimate's timestamp",
      .policy = InputPolicy::interpolate(kDefaultTruthToleranceNs)};

  struct Params {
    std::string alignment = "se3";
    int align_frames = 0;
    int delta = 1;
    std::string output_path;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kEstimate).input(kTruth)
        .metric("matched_count", "count", MetricGoal::kNone, "estimated poses with a ground-truth pose")
        .metric("rpe_pairs_count", "count", MetricGoal::kNone, "pose pairs delta apart scored by the RPE")
        .metric("alignment_scale", "", MetricGoal::kNone, "scale of the alignment (1 unless sim3 or scale)")
        .metric("ate_rmse_m", "m", MetricGoal::kLower, "root mean square absolute trajectory error")
        .metric("ate_mean_m", "m", MetricGoal::kLower, "mean absolute trajectory error")
        .metric("ate_median_m", "m", MetricGoal::kLower, "median absolute trajectory error")
        .metric("ate_std_m", "m", MetricGoal::kLower, "standard deviation of the absolute trajectory error")
        .metric("ate_min_m", "m", MetricGoal::kLower, "smallest absolute trajectory error")
        .metric("ate_max_m", "m", MetricGoal::kLower, "largest absolute trajectory error")
        .metric("ate_rot_rmse_deg", "deg", MetricGoal::kLower, "root mean square rotation angle between aligned estimate and truth")
        .metric("ate_rot_max_deg", "deg", MetricGoal::kLower, "largest rotation angle between aligned estimate and truth")
        .metric("tilt_rmse_deg", "deg", MetricGoal::kLower, "root mean square angle between estimated and true world z in the body frame (roll/pitch error)")
        .metric("tilt_max_deg", "deg", MetricGoal::kLower, "largest angle between estimated and true world z in the body frame")
        .metric("rpe_trans_rmse_m", "m", MetricGoal::kLower, "root mean square translation of the relative pose error")
        .metric("rpe_trans_mean_m", "m", MetricGoal::kLower, "mean translation of the relative pose error")
        .metric("rpe_trans_max_m", "m", MetricGoal::kLower, "largest translation of the relative pose error")
        .metric("rpe_rot_rmse_deg", "deg", MetricGoal::kLower, "root mean square rotation angle of the relative pose error")
        .metric("rpe_rot_mean_deg", "deg", MetricGoal::kLower, "mean rotation angle of the relative pose error")
        .metric("rpe_rot_max_deg", "deg", MetricGoal::kLower, "largest rotation angle of the relative pose error");
  }
  explicit Trajectory(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  Metrics metrics() const override;

  // A similarity p -> scale * rotation * p + translation.
  struct Similarity {
    cv::Matx33d rotation = cv::Matx33d::eye();
    cv::Vec3d translation{0, 0, 0};
    double scale = 1.0;
  };
  // The alignment `alignment` (none, se3, sim3, scale) of `from` onto `to` (same length), fitted in
  // least squares (exposed for tests).
  static Similarity fit_alignment(const std::vector<cv::Vec3d>& from, const std::vector<cv::Vec3d>& to,
                                  const std::string& alignment);

 private:
  struct Sample {
    std::uint64_t frame = 0;
    std::int64_t timestamp_ns = 0;
    RigidTransform estimate, truth;
  };
  struct Scored {
    cv::Vec3d aligned_position;
    double ate_m = 0;
    double ate_rot_deg = 0;
    double tilt_deg = 0;
    double rpe_trans_m = std::numeric_limits<double>::quiet_NaN();  // of the pair starting here
    double rpe_rot_deg = std::numeric_limits<double>::quiet_NaN();
  };
  std::string csv() const;

  Params params_;
  std::vector<Sample> samples_;
  std::vector<Scored> scored_;  // filled at close()
  double scale_ = 1.0;
};

}  // namespace visionpipe::eval
