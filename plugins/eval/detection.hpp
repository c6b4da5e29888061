// eval.detection — scores a detector against ground truth: the recognition rate of a labelled crop
// set (the cooperative-localisation paper's measure), or precision / recall / average precision of
// boxes on full frames.
//
// Purpose: mode crops: each frame is one crop. It is a positive when its truth has a box, and
//          "recognised" when (it has a detection) == (it is a positive). recognition_rate_pct =
//          (TP + TN) / samples. For AP the crops with a detection are ranked by their best score
//          (crops without one are never retrieved, so the recall may stop below 100 %).
//          mode frames: per frame, detections are taken by decreasing score (ties: in the order
//          they came) and each is matched to the not yet matched truth box of highest IoU, if that
//          IoU >= `iou` (greedy matching by score: a later duplicate of a matched box is a false
//          positive even when its IoU is higher); with match_labels only boxes of the same label
//          match. Over the run, all detections are ranked by score (stable: frame order, then the
//          order within the frame) and the average precision is the VOC all-point interpolated one
//          (area under the precision-recall curve made monotone from the right).
// Per-frame metrics packet: crops: positive, detected, correct (0/1); frames: true_positives,
//          false_positives, false_negatives.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe eval.detection`.
// Final metrics (percentages in [0, 100]; a ratio with a zero denominator is NaN, null in
// metrics.json):
//   crops:  recognition_rate_pct, precision_pct, recall_pct (= true-positive rate),
//           true_negative_rate_pct, average_precision_pct, true_positives, false_positives,
//           true_negatives, false_negatives, positives, negatives, samples
//   frames: precision_pct, recall_pct, average_precision_pct, true_positives, false_positives,
//           false_negatives, ground_truth_objects, detections, samples (frames), mean_iou and
//           min_iou (over the true positives: how well the matched boxes fit)
// Errors:  process: detections and truth of one frame for different image sizes (both set);
//          a box with a negative or non-finite size.
//
//   - id: evaluate
//     stage: eval.detection
//     params: {mode: crops}
//     inputs: {detections: detect.detections, truth: samples.truth}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::eval {

class DetectionEval final : public Stage {
 public:
  static constexpr std::string_view kName = "eval.detection";
  static constexpr std::string_view kSummary =
      "detector scores: recognition rate on crops, or precision / recall / VOC AP at an IoU on frames";
  static constexpr InputPort<Detections> kDetections{"detections", "the detector's output"};
  static constexpr InputPort<Detections> kTruth{"truth", "ground truth of the same frame"};
  static constexpr OutputPort<Metrics> kMetrics{"metrics", "this frame's result"};

  struct Params {
    std::string mode = "frames";
    double iou = 0.5;
    bool match_labels = false;
    bool log_each_frame = false;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kDetections).input(kTruth).output(kMetrics)
        .metric("samples", "count", MetricGoal::kNone, "samples scored (crops or frames)")
        .metric("true_positives", "count", MetricGoal::kNone, "detections matched to a true object (or positive crops accepted)")
        .metric("false_positives", "count", MetricGoal::kNone, "detections without a true object (or negative crops accepted)")
        .metric("false_negatives", "count", MetricGoal::kNone, "true objects not detected (or positive crops refused)")
        .metric("precision_pct", "pct", MetricGoal::kHigher, "true positives / all detections")
        .metric("recall_pct", "pct", MetricGoal::kHigher, "true positives / all true objects")
        .metric("average_precision_pct", "pct", MetricGoal::kHigher, "area under the precision-recall curve of the ranked detections")
        .metric("true_negatives", "count", MetricGoal::kNone, "negative crops refused (crops mode)")
        .metric("positives", "count", MetricGoal::kNone, "positive crops (crops mode)")
        .metric("negatives", "count", MetricGoal::kNone, "negative crops (crops mode)")
        .metric("recognition_rate_pct", "pct", MetricGoal::kHigher, "crops classified correctly (crops mode)")
        .metric("true_negative_rate_pct", "pct", MetricGoal::kHigher, "negative crops refused / negative crops (crops mode)")
        .metric("ground_truth_objects", "count", MetricGoal::kNone, "true objects over all frames (frames mode)")
        .metric("detections", "count", MetricGoal::kNone, "detections over all frames (frames mode)")
        .metric("mean_iou", "", MetricGoal::kHigher, "mean IoU of the true positives with their truth boxes (frames mode)")
        .metric("min_iou", "", MetricGoal::kHigher, "smallest IoU of a true positive with its truth box (frames mode)");
  }
  explicit DetectionEval(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // One ranked retrieval: a detection (frames) or a detected crop (crops).
  struct Ranked {
    double score = 0.0;
    bool true_positive = false;
  };
  // VOC all-point interpolated AP in [0, 1] of `ranked` (in retrieval order after a stable sort by
  // decreasing score) against `relevant` objects (exposed for tests).
  static double average_precision(std::vector<Ranked> ranked, std::uint64_t relevant);
  // Intersection over union of two boxes; 0 when either is empty.
  static double iou(const cv::Rect2d& a, const cv::Rect2d& b);

 private:
  Params params_;
  std::vector<Ranked> ranked_;
  std::uint64_t samples_ = 0, true_positives_ = 0, false_positives_ = 0, true_negatives_ = 0, false_negatives_ = 0;
  std::uint64_t positives_ = 0, negatives_ = 0, truth_objects_ = 0, detections_ = 0;
  double matched_iou_sum_ = 0.0, matched_iou_min_ = 1.0;  // over the true positives (frames)
};

}  // namespace visionpipe::eval
