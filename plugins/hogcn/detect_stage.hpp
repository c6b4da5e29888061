// hogcn.detect_svm — objects by a linear SVM on HOG + Colour Names window features (the RGB-D +
// IMU cooperative localisation paper, section 3), from a model file hogcn.train_svm wrote.
//
// Purpose: mode sliding: scan an image pyramid with the model's window (detector.hpp), keep windows
//          scoring >= score_threshold, remove overlapping ones by non-maximum suppression, report the
//          strongest. mode whole_image: the whole image resized to the window is one sample; one
//          detection covering the image when its score >= score_threshold (classifies labelled crops).
//          open() loads the model and refuses one whose format version, features, window_px,
//          cell_px or Colour Names table differ from this stage's parameters.
// Output:  one box per object, strongest first; score = the SVM decision value (> 0 = the object
//          side of the margin); label = the `label` parameter (the class index, or object index of
//          a scene, these detections stand for; 0 by default), label_name from the model. Grey and BGRA input is
//          converted to BGR.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe hogcn.detect_svm`.
// Errors:  open: unreadable/invalid model file or table, another model version or feature set
//          (the message names the file and the key); process: an empty or non-8-bit image, in
//          sliding mode an image smaller than min_object_px, in whole_image mode one smaller than
//          a cell.
//
//   - id: detect
//     stage: hogcn.detect_svm
//     params: {model: ../../share/models/hogcn-two-robots.json, min_object_px: 120, score_threshold: 0, label: 1}
//     inputs: {image: camera.image}
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <visionpipe/visionpipe.hpp>

#include "detector.hpp"
#include "model.hpp"

namespace visionpipe::hogcn {

class DetectStage final : public Stage {
 public:
  static constexpr std::string_view kName = "hogcn.detect_svm";
  // The family is the plugin's folder; the old name works, with a warning, for one release.
  static constexpr std::array<std::string_view, 1> kDeprecatedNames{"detect.hogcn_svm"};
  static constexpr std::string_view kSummary =
      "HOG + Colour Names linear-SVM detector: sliding window over an image pyramid with NMS, or whole-image";
  static constexpr InputPort<Image> kImage{"image", "8-bit BGR image"};
  static constexpr OutputPort<Detections> kDetections{"detections", "objects, strongest first"};

  struct Params {
    std::string model;
    std::string features = "hog+cn";
    int window_px = 64;
    int cell_px = 8;
    std::string color_names_table;
    std::string mode = "sliding";
    int stride_cells = 1;
    double scale_step = 1.2;
    double min_object_px = 64.0;
    double max_object_px = 0.0;
    double score_threshold = 0.0;
    double nms_threshold = 0.3;
    int max_detections = 20;
    int label = 0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kImage).output(kDetections)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("detections_count", "count", MetricGoal::kNone, "detections over all frames")
        .metric("windows_scored_count", "count", MetricGoal::kNone, "windows the model scored");
  }
  explicit DetectStage(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  std::unique_ptr<ColorNamesTable> owned_table_;
  LinearModel model_;
  std::optional<SlidingWindowDetector> detector_;
  ScanOptions scan_;
  std::uint64_t frames_ = 0, detections_ = 0;
};

}  // namespace visionpipe::hogcn
