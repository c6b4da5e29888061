// eval.position — accuracy of estimated 3-D positions against ground truth, as the localisation
// papers tabulate it.
//
// Purpose: per frame, each estimated point is matched to the ground-truth point with the same id
//          (or, with match: index, the same position in the list) and its error e = estimate - truth
//          measured; over the run, the statistics of those errors. Both inputs must be in the same
//          coordinate frame (metres): by default (require_same_frame) both packets must name a frame
//          and the same one, else the frame is refused naming both (move one with
//          geometry.transform); require_same_frame: false compares whatever arrives.
// Per-frame metrics packet: matched_count, missed_count (truth without an estimate),
//          extra_count (estimates without a truth) and, when something matched, error_mm (mean
//          Euclidean error) and error_{x,y,z}_mm (mean signed error per axis).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe eval.position`.
// Final metrics (all errors in millimetres; std is the population one, divided by n):
//   frames_count, matched_count, missed_count, extra_count,
//   mean_error_mm, rmse_mm, max_error_mm, min_error_mm, std_error_mm (of the Euclidean error),
//   mean_error_{x,y,z}_mm (signed: the bias), mean_abs_error_{x,y,z}_mm, max_abs_error_{x,y,z}_mm,
//   std_error_{x,y,z}_mm, rmse_{x,y,z}_mm, last_error_mm (the last scored frame's); the error
//   statistics are NaN (null in metrics.json) when nothing matched. With success_limit_mm > 0 also
//   within_limit_pct and success (1 or 0: something scored, nothing missed, every error within the
//   limit), whose mean over a sweep's repeats is a success rate (the service-robot paper's Table 2).
//   Range: rmse_distance_m (the panoramic paper's Eq. 9: the RMSE of |estimate| - |truth|, the
//   distances from the frame's origin, e.g. the robot's centre in its body frame) and
//   mean_distance_error_mm (its mean, signed).
//   Covariance: when the estimate carries one per point (Points3D::covariance), each error's NEES
//   e^T S^-1 e (normalised estimation error squared): nees_count, mean_nees (3 for a consistent
//   3-D estimate), nees_within_95_pct (95 when consistent); null without covariance.
// Time:    nothing here assumes that both inputs come from the same frame: a pipeline may match
//          the truth to the estimate's timestamp with a non-exact policy, e.g.
//          `truth: {from: mocap.points, policy: nearest, tolerance_ms: 5}` (points3d has no
//          interpolation); frames are counted and named by the estimate's frame index.
// Errors:  process: match id with ids missing or not one per point, duplicate ids, an empty or a
//          different frame name with require_same_frame, truth_ids with a truth packet without ids.
//
//   - id: evaluate
//     stage: eval.position
//     inputs: {estimate: triangulate.points, truth: scene.positions.0}
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::eval {

class Position final : public Stage {
 public:
  static constexpr std::string_view kName = "eval.position";
  static constexpr std::string_view kSummary =
      "position error (Euclidean, per axis, RMSE) of estimated 3-D points against ground truth";
  static constexpr InputPort<Points3D> kEstimate{"estimate", "estimated positions, metres"};
  static constexpr InputPort<Points3D> kTruth{"truth", "ground-truth positions, metres"};
  static constexpr OutputPort<Metrics> kMetrics{"metrics", "this frame's errors"};

  struct Params {
    std::string match = "id";
    bool require_same_frame = true;
    std::vector<int> truth_ids;
    bool log_each_frame = true;
    int per_frame_limit = 100;
    double success_limit_mm = 0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kEstimate).input(kTruth).output(kMetrics)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("matched_count", "count", MetricGoal::kNone, "estimates matched to a true position")
        .metric("missed_count", "count", MetricGoal::kNone, "true positions without an estimate")
        .metric("extra_count", "count", MetricGoal::kNone, "estimates without a true position")
        .metric("mean_error_mm", "mm", MetricGoal::kLower, "mean 3-D distance estimate - truth")
        .metric("rmse_mm", "mm", MetricGoal::kLower, "root mean square 3-D error")
        .metric("max_error_mm", "mm", MetricGoal::kLower, "largest 3-D error")
        .metric("min_error_mm", "mm", MetricGoal::kLower, "smallest 3-D error")
        .metric("std_error_mm", "mm", MetricGoal::kLower, "standard deviation of the 3-D error")
        .metric("mean_error_{axis:text}_mm", "mm", MetricGoal::kNone, "mean signed error along an axis (x, y, z): a bias, either sign")
        .metric("mean_abs_error_{axis:text}_mm", "mm", MetricGoal::kLower, "mean absolute error along an axis (x, y, z)")
        .metric("max_abs_error_{axis:text}_mm", "mm", MetricGoal::kLower, "largest absolute error along an axis (x, y, z)")
        .metric("std_error_{axis:text}_mm", "mm", MetricGoal::kLower, "standard deviation of the error along an axis (x, y, z)")
        .metric("rmse_{axis:text}_mm", "mm", MetricGoal::kLower, "root mean square error along an axis (x, y, z)")
        .metric("last_error_mm", "mm", MetricGoal::kLower, "3-D error of the last frame scored (mean over its targets): where a run ends up")
        .metric("within_limit_pct", "pct", MetricGoal::kHigher, "share of the errors within success_limit_mm (with success_limit_mm > 0)")
        .metric("success", "", MetricGoal::kHigher,
                "1 when some target was scored, none missed and every error within success_limit_mm, else 0 (with success_limit_mm > 0): "
                "its mean over a sweep's repeats is the success rate")
        .metric("rmse_distance_m", "m", MetricGoal::kLower,
                "RMSE of the distance from the frame's origin, |estimate| - |truth| (the panoramic paper's Eq. 9)")
        .metric("mean_distance_error_mm", "mm", MetricGoal::kNone, "mean signed |estimate| - |truth|: a range bias")
        .metric("nees_count", "count", MetricGoal::kNone, "matched estimates that carried a covariance")
        .metric("mean_nees", "", MetricGoal::kNone,
                "mean e^T S^-1 e over those: 3 when the covariance S is right, more when it is too small")
        .metric("nees_within_95_pct", "pct", MetricGoal::kNone,
                "share of those whose NEES is within the chi-square 95 % bound (7.815): 95 when consistent")
        .metric("frame{frame}_error_mm", "mm", MetricGoal::kLower, "3-D error of the one target of a frame (first per_frame_limit frames)")
        .metric("frame{frame}_id{id}_error_mm", "mm", MetricGoal::kLower, "3-D error of target id of a frame with several (first per_frame_limit frames)");
  }
  explicit Position(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  struct Match {
    std::uint64_t frame = 0;
    int id = 0;                 // truth id (index with match: index)
    cv::Vec3d error_mm;         // estimate - truth
    double distance_error_mm = 0;  // |estimate| - |truth|: distances from the frame's origin
    double nees = std::numeric_limits<double>::quiet_NaN();  // e^T S^-1 e, when the estimate has a covariance S
  };
  // One frame's matches (exposed for tests); counts through the pointers.
  std::vector<Match> match_frame(const Points3D& estimate, const Points3D& truth, std::uint64_t frame,
                                 size_t* missed, size_t* extra) const;

 private:
  Points3D selected(const Points3D& truth, std::uint64_t frame) const;  // the truth_ids subset
  Params params_;
  std::vector<Match> matches_;
  std::uint64_t frames_ = 0, missed_ = 0, extra_ = 0;
  double error_sum_mm_ = 0;  // of the Euclidean errors so far, for the running mean in the log
};

}  // namespace visionpipe::eval
