// hogcn.detect_svm — objects by a linear SVM on HOG + Colour Names window features (the RGB-D +
// IMU cooperative localisation paper, section 3), from a model file hogcn.train_svm wrote.
//
// Purpose: mode sliding: scan an image pyramid with the model's window (detector.hpp), keep windows
//          scoring >= score_threshold, remove overlapping ones by non-maximum suppression, report the
//          strongest. mode whole_image: the whole image resized to the window is one sample; one
//          detection covering the image when its score >= score_threshold (classifies labelled crops).
//          open() loads the model and refuses one whose format version, features, window_px,
//          cell_px or Colour Names table differ from this stage's parameters.
// Ports:   in  image       (image)       8-bit BGR (grey and BGRA are converted)
//          out detections  (detections)  one box per object, strongest first; score = SVM decision
//                                        value (> 0 = object side of the margin); label 0, label_name
//                                        from the model; image_size and camera of the image
// Params:  model              path    model file (required)
//          features           enum    hog | cn | hog+cn, must equal the model's      default hog+cn
//          window_px          int     [16, 512] window side, must equal the model's   default 64
//          cell_px            int     [2, 64] cell side, must equal the model's       default 8
//          color_names_table  path    table file; empty = derived (must be the model's)  default ""
//          mode               enum    sliding | whole_image                          default sliding
//          stride_cells       int     [1, 16] window step, cells                     default 1
//          scale_step         double  [1.01, 4] size ratio of consecutive pyramid levels  default 1.2
//          min_object_px      double  [8, 10000] smallest object searched             default 64
//          max_object_px      double  [0, 1e5] largest object searched; 0 = no limit   default 0
//          score_threshold    double  [-100, 100] smallest score reported             default 0
//          nms_threshold      double  [0, 1] IoU above which the weaker window is dropped  default 0.3
//          max_detections     int     [1, 10000] strongest detections kept            default 20
// Errors:  open: unreadable/invalid model file or table, another model version or feature set
//          (the message names the file and the key); process: an empty or non-8-bit image, in
//          sliding mode an image smaller than min_object_px, in whole_image mode one smaller than
//          a cell.
// Metrics: frames_count, detections_count, windows_scored_count.
//
//   - id: detect
//     stage: hogcn.detect_svm
//     params: {model: ../../share/models/hogcn_robot.json, min_object_px: 48, score_threshold: 0.2}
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
