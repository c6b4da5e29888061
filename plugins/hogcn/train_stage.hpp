// hogcn.train_svm — trains the linear soft-margin SVM of the HOG + Colour Names detector (the RGB-D
// + IMU cooperative localisation paper, section 3.2) and writes its model file (model.hpp).
//
// Purpose: a sink fed by labelled images (io.labelled_images, sim.detection_samples). Per frame:
//          every truth box is a positive (the box resized to the window, the frame around it as the
//          HOG margin; mirrored too with flip_positives); a frame without boxes is a negative (the
//          whole image resized to the window); random_negatives_per_frame background windows (at
//          most 20 % of their area on a truth box, side log-uniform from one window to 3/4 of the
//          image's shorter side, random place, seeded; none from an image under 4/3 window) are
//          negatives.
//          At close(): cv::ml::SVM (C_SVC, LINEAR kernel, C) on the descriptors, collapsed to one
//          weight vector + bias; then mining_rounds rounds of hard-negative mining: the stored
//          frames are scanned with the current model (detector.hpp), windows scoring
//          >= mining_threshold that cover a truth box by IoU < 0.3 are added as negatives (at most
//          mining_max_per_frame per frame), and the SVM is retrained. The model file is written
//          atomically: a failed run writes nothing.
//          A truth without boxes makes its image a negative one. Grey and BGRA input is converted to
//          BGR.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe hogcn.train_svm`.
// Errors:  open: an unreadable table, the model path is the run's metrics.json/timing.json;
//          process: an empty or non-8-bit image, a truth box smaller than min_positive_px (with
//          small_positives: error; with skip it is no positive, but random negatives and mining
//          still keep off it, and its frame is no negative image) or outside
//          the image; close: no positive or no negative sample (e.g. an empty training folder), an
//          SVM failure. After any error of this stage, or when a frame arrives while the run is
//          stopping, no model file is written. Limit: close() is not told whether the run failed, so
//          a failure elsewhere that leaves this stage no further frame to see still trains on the
//          frames received and writes the model.
//
//   - id: train
//     stage: hogcn.train_svm
//     params: {model: hogcn_model.json, features: hog+cn, C: 1, mining_rounds: 1}
//     inputs: {image: samples.image, truth: samples.truth}
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

#include "features.hpp"
#include "model.hpp"

namespace visionpipe::hogcn {

// Training samples and the SVM, independent of the stage (tests call it directly).
struct TrainingSet {
  std::vector<float> descriptors;  // rows of descriptor_length
  std::vector<int> labels;         // +1 object, -1 background
  void add(const std::vector<float>& d, int label) {
    descriptors.insert(descriptors.end(), d.begin(), d.end());
    labels.push_back(label);
  }
  size_t size() const { return labels.size(); }
};

// Linear C-SVC with OpenCV ml, collapsed to weights + bias (score > 0 = label +1). Returns the
// percentage of training samples the model classifies correctly in `accuracy_pct`.
void train_linear_svm(const TrainingSet& set, int descriptor_length, double c, std::vector<float>& weights,
                      double& bias, double& accuracy_pct);

class TrainStage final : public Stage {
 public:
  static constexpr std::string_view kName = "hogcn.train_svm";
  // The family is the plugin's folder; the old name works, with a warning, for one release.
  static constexpr std::array<std::string_view, 1> kDeprecatedNames{"train.hogcn_svm"};
  static constexpr std::string_view kSummary =
      "trains the HOG + Colour Names linear SVM (OpenCV ml, hard-negative mining) and writes the model file";
  static constexpr InputPort<Image> kImage{"image", "8-bit BGR image: a crop or a full frame"};
  static constexpr InputPort<Detections> kTruth{"truth", "object boxes in pixels; none = a negative image"};

  struct Params {
    std::string model;
    std::string features = "hog+cn";
    int window_px = 64;
    int cell_px = 8;
    std::string color_names_table;
    double C = 1.0;
    bool flip_positives = true;
    int random_negatives_per_frame = 2;
    int seed = 1;
    int min_positive_px = 8;
    std::string small_positives = "error";
    std::string label_name;
    int mining_rounds = 0;
    double mining_threshold = 0.0;
    int mining_max_per_frame = 10;
    double mining_min_object_px = 64.0;
    double mining_scale_step = 1.2;
    int max_stored_frames = 200;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kImage).input(kTruth)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("positives_count", "count", MetricGoal::kNone, "positive windows trained on")
        .metric("small_positives_skipped_count", "count", MetricGoal::kNone,
                "truth boxes under min_positive_px left out (small_positives: skip)")
        .metric("negatives_count", "count", MetricGoal::kNone, "negative windows trained on")
        .metric("hard_negatives_count", "count", MetricGoal::kNone, "negatives added by hard-negative mining")
        .metric("mining_rounds_count", "count", MetricGoal::kNone, "hard-negative mining rounds done")
        .metric("descriptor_length", "count", MetricGoal::kNone, "values per window descriptor")
        .metric("training_accuracy_pct", "pct", MetricGoal::kHigher, "training windows the final model classifies correctly");
  }
  explicit TrainStage(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  Metrics metrics() const override;

 private:
  struct StoredFrame {
    cv::Mat image;
    std::vector<cv::Rect2d> boxes;
  };
  void add_random_negatives(const cv::Mat& image, const std::vector<cv::Rect2d>& boxes);
  void train_and_mine();

  Params params_;
  FeatureOptions options_;
  std::unique_ptr<ColorNamesTable> owned_table_;
  const ColorNamesTable* table_ = nullptr;
  std::optional<FeatureExtractor> extractor_;
  std::mt19937 random_;
  TrainingSet set_;
  std::vector<StoredFrame> stored_;
  std::string truth_label_;
  bool failed_ = false;
  std::uint64_t frames_ = 0, positives_ = 0, small_skipped_ = 0, negatives_ = 0, hard_negatives_ = 0, rounds_done_ = 0;
  double accuracy_pct_ = 0.0;
};

}  // namespace visionpipe::hogcn
