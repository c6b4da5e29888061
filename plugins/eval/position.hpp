// eval.position — accuracy of estimated 3-D positions against ground truth, as the localisation
// papers tabulate it.
//
// Purpose: per frame, each estimated point is matched to the ground-truth point with the same id
//          (or, with match: index, the same position in the list) and its error e = estimate - truth
//          measured; over the run, the statistics of those errors. Both inputs must be in the same
//          coordinate frame (metres); with require_same_frame the frame names must also be equal.
// Ports:   in  estimate  (points3d)  estimated positions
//          in  truth     (points3d)  ground-truth positions
//          out metrics   (metrics)   per frame: matched_count, missed_count (truth without an
//                                    estimate), extra_count (estimates without a truth) and, when
//                                    something matched, error_mm (mean Euclidean error) and
//                                    error_{x,y,z}_mm (mean signed error per axis)
// Params:  match               enum  id | index                                        default id
//          require_same_frame  bool  the two packets' frame names must be equal         default false
//          truth_ids           int_list  evaluate only these truth ids (e.g. the ball, not the
//                                    scene's other targets); empty = all               default []
//          log_each_frame      bool  log (info) each frame's error and the running mean error,
//                                    so a run prints the per-position table as it goes  default true
//          per_frame_limit     int   [0, 100000] frames that get their own final metric
//                                    frame<k>_error_mm (k = frame index; frame<k>_id<i>_error_mm when
//                                    a frame has several targets); 0 = none             default 100
// Final metrics (all errors in millimetres; std is the population one, divided by n):
//   frames_count, matched_count, missed_count, extra_count,
//   mean_error_mm, rmse_mm, max_error_mm, min_error_mm, std_error_mm (of the Euclidean error),
//   mean_error_{x,y,z}_mm (signed: the bias), mean_abs_error_{x,y,z}_mm, max_abs_error_{x,y,z}_mm,
//   std_error_{x,y,z}_mm, rmse_{x,y,z}_mm; the error statistics are NaN (null in metrics.json)
//   when nothing matched.
// Errors:  process: match id with ids missing or not one per point, duplicate ids, different frame
//          names with require_same_frame, truth_ids with a truth packet without ids.
//
//   - id: evaluate
//     stage: eval.position
//     inputs: {estimate: triangulate.points, truth: scene.positions0}
#pragma once

#include <cstdint>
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
    bool require_same_frame = false;
    std::vector<int> truth_ids;
    bool log_each_frame = true;
    int per_frame_limit = 100;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() { return Contract{}.input(kEstimate).input(kTruth).output(kMetrics); }
  explicit Position(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  struct Match {
    std::uint64_t frame = 0;
    int id = 0;                 // truth id (index with match: index)
    cv::Vec3d error_mm;         // estimate - truth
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
