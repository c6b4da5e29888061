#include "detection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

namespace visionpipe::eval {

namespace {

void check_boxes(const Detections& d, const char* which, std::uint64_t frame) {
  for (size_t i = 0; i < d.items.size(); ++i) {
    const cv::Rect2d& b = d.items[i].box;
    if (!std::isfinite(b.x) || !std::isfinite(b.y) || !std::isfinite(b.width) || !std::isfinite(b.height) ||
        b.width < 0 || b.height < 0)
      VP_THROW("frame " << frame << ": " << which << " box " << i << " (" << b.x << ", " << b.y << ", " << b.width
                        << " x " << b.height << ") has a negative or non-finite size");
  }
}

double percent(std::uint64_t part, std::uint64_t whole) {
  return 100.0 * static_cast<double>(part) / static_cast<double>(whole);
}

}  // namespace

void DetectionEval::Params::declare(ParamBinder<Params>& b) {
  b.field("mode", &Params::mode, "crops: one labelled crop per frame (recognition rate); frames: boxes on full frames")
      .choices({"crops", "frames"});
  b.field("iou", &Params::iou, "frames: intersection over union a detection needs to match a truth box")
      .range(0.0, 1.0)
      .check({"> 0", [](const ParamValue& v) -> std::string {
                const double x = std::holds_alternative<double>(v) ? std::get<double>(v)
                                 : std::holds_alternative<std::int64_t>(v)
                                     ? static_cast<double>(std::get<std::int64_t>(v))
                                     : 1.0;
                return x > 0.0 ? std::string{} : "must be greater than 0, got " + format_value(v);
              }});
  b.field("match_labels", &Params::match_labels, "frames: a detection matches only truth boxes of the same label");
  b.field("log_each_frame", &Params::log_each_frame, "log each frame's result");
}

double DetectionEval::iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area();
  const double uni = a.area() + b.area() - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

double DetectionEval::average_precision(std::vector<Ranked> ranked, std::uint64_t relevant) {
  if (relevant == 0) return 0.0;
  std::stable_sort(ranked.begin(), ranked.end(), [](const Ranked& a, const Ranked& b) { return a.score > b.score; });
  // Precision at each rank, then made non-increasing from the right (the interpolation), and summed
  // over the ranks where the recall grows (each true positive adds 1 / relevant of recall).
  std::vector<double> precision(ranked.size());
  std::uint64_t hits = 0;
  for (size_t i = 0; i < ranked.size(); ++i) {
    if (ranked[i].true_positive) ++hits;
    precision[i] = static_cast<double>(hits) / static_cast<double>(i + 1);
  }
  for (size_t i = ranked.size(); i-- > 1;) precision[i - 1] = std::max(precision[i - 1], precision[i]);
  double ap = 0.0;
  for (size_t i = 0; i < ranked.size(); ++i)
    if (ranked[i].true_positive) ap += precision[i];
  return ap / static_cast<double>(relevant);
}

void DetectionEval::process(ProcessContext& ctx) {
  const std::uint64_t frame = ctx.frame_index();
  const Detections& detections = ctx.require(kDetections);
  const Detections& truth = ctx.require(kTruth);
  check_boxes(detections, "detection", frame);
  check_boxes(truth, "truth", frame);
  const auto known = [](cv::Size s) { return s.width > 0 && s.height > 0; };
  if (known(detections.image_size) && known(truth.image_size) && detections.image_size != truth.image_size)
    VP_THROW("frame " << frame << ": the detections are for a " << detections.image_size.width << "x"
                      << detections.image_size.height << " image, the truth for " << truth.image_size.width << "x"
                      << truth.image_size.height << " (not the same frame?)");
  ++samples_;
  Metrics out;
  std::ostringstream line;
  if (params_.mode == "crops") {
    const bool positive = !truth.items.empty();
    const bool detected = !detections.items.empty();
    ++(positive ? positives_ : negatives_);
    if (positive && detected) ++true_positives_;
    if (!positive && detected) ++false_positives_;
    if (!positive && !detected) ++true_negatives_;
    if (positive && !detected) ++false_negatives_;
    if (detected) {
      double best = detections.items.front().score;
      for (const auto& d : detections.items) best = std::max(best, d.score);
      ranked_.push_back({best, positive});
    }
    out.values = {{"positive", positive ? 1.0 : 0.0},
                  {"detected", detected ? 1.0 : 0.0},
                  {"correct", positive == detected ? 1.0 : 0.0}};
    line << "frame " << frame << " (" << truth.camera << "): " << (positive ? "positive" : "negative") << ", "
         << (detected ? "detected" : "not detected");
  } else {
    std::vector<size_t> order(detections.items.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return detections.items[a].score > detections.items[b].score;
    });
    std::vector<bool> matched(truth.items.size(), false);
    std::uint64_t tp = 0, fp = 0;
    for (size_t k : order) {
      const Detection& d = detections.items[k];
      double best_iou = 0.0;
      size_t best = truth.items.size();
      for (size_t t = 0; t < truth.items.size(); ++t) {
        if (matched[t] || (params_.match_labels && truth.items[t].label != d.label)) continue;
        const double overlap = iou(d.box, truth.items[t].box);
        if (overlap > best_iou) {
          best_iou = overlap;
          best = t;
        }
      }
      const bool hit = best < truth.items.size() && best_iou >= params_.iou;
      if (hit) {
        matched[best] = true;
        matched_iou_sum_ += best_iou;
        matched_iou_min_ = std::min(matched_iou_min_, best_iou);
      }
      ++(hit ? tp : fp);
      ranked_.push_back({d.score, hit});
    }
    const std::uint64_t fn = truth.items.size() - tp;
    true_positives_ += tp;
    false_positives_ += fp;
    false_negatives_ += fn;
    truth_objects_ += truth.items.size();
    detections_ += detections.items.size();
    out.values = {{"true_positives", static_cast<double>(tp)},
                  {"false_positives", static_cast<double>(fp)},
                  {"false_negatives", static_cast<double>(fn)}};
    line << "frame " << frame << " (" << truth.camera << "): " << tp << " true positive(s), " << fp
         << " false positive(s), " << fn << " missed of " << truth.items.size();
  }
  if (params_.log_each_frame) ctx.log(LogLevel::kInfo, line.str());
  ctx.put(kMetrics, std::move(out));
}

Metrics DetectionEval::metrics() const {
  Metrics m;
  auto& v = m.values;
  v["samples"] = static_cast<double>(samples_);
  v["true_positives"] = static_cast<double>(true_positives_);
  v["false_positives"] = static_cast<double>(false_positives_);
  v["false_negatives"] = static_cast<double>(false_negatives_);
  const std::uint64_t relevant = true_positives_ + false_negatives_;  // positives / truth objects
  // A ratio with a zero denominator has no value: NaN (null in metrics.json), never left out or 0.
  const double none = std::numeric_limits<double>::quiet_NaN();
  v["precision_pct"] =
      true_positives_ + false_positives_ > 0 ? percent(true_positives_, true_positives_ + false_positives_) : none;
  v["recall_pct"] = relevant > 0 ? percent(true_positives_, relevant) : none;
  v["average_precision_pct"] = relevant > 0 ? 100.0 * average_precision(ranked_, relevant) : none;
  if (params_.mode == "crops") {
    v["true_negatives"] = static_cast<double>(true_negatives_);
    v["positives"] = static_cast<double>(positives_);
    v["negatives"] = static_cast<double>(negatives_);
    v["recognition_rate_pct"] = samples_ > 0 ? percent(true_positives_ + true_negatives_, samples_) : none;
    v["true_negative_rate_pct"] = negatives_ > 0 ? percent(true_negatives_, negatives_) : none;
  } else {
    v["ground_truth_objects"] = static_cast<double>(truth_objects_);
    v["detections"] = static_cast<double>(detections_);
    v["mean_iou"] = true_positives_ > 0 ? matched_iou_sum_ / static_cast<double>(true_positives_) : none;
    v["min_iou"] = true_positives_ > 0 ? matched_iou_min_ : none;
  }
  return m;
}

}  // namespace visionpipe::eval
