// detect.dnn — object detection with a YOLO network run by OpenCV's DNN module (CPU).
//
// Purpose: the panoramic paper's YOLOv3 robot detector. Loads a Darknet network (`model` a .cfg,
//          `weights` its .weights, as YOLOv3 ships) or an ONNX one (`model` a .onnx), resizes each
//          image to the network input (stretched, or letterboxed: scaled to fit with the aspect ratio
//          kept and padded with pad_value), runs it on OpenCV's own backend on the CPU, decodes every
//          output row into a box, keeps boxes whose score reaches score_threshold and whose
//          class passes the `classes` filter, applies non-maximum suppression (per class, or over all
//          classes), and maps the boxes back to the original image. score_threshold and
//          nms_threshold are reconfigurable (a runtime profile: a detector threshold per medium).
// Decoding: yolo      rows [cx, cy, w, h, objectness, score_0 .. score_C-1], box normalised to the
//                     network input, class scores already multiplied by the objectness: what
//                     OpenCV's Darknet importer produces (its Region layer applies the sigmoids, the
//                     grid offsets and the anchors of each [yolo] layer, and zeroes class scores
//                     below that layer's `thresh`, 0.2 by default). score = max class score.
//           yolo_raw  a [1, N, 5 + C] (or [N, 5 + C]) tensor, YOLOv5-style ONNX exports: box in
//                     network-input pixels, objectness and class probabilities as probabilities;
//                     score = objectness x best class probability.
//           auto      yolo for a .cfg model, yolo_raw for an .onnx one.
// Output:  boxes in the image's pixels (SDK convention: origin at the centre of the top-left
//          pixel), clipped to the image, highest score first; label = class index, label_name =
//          its name from `names` (else the index as text). BGRA and grey input is converted to BGR.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe detect.dnn`.
// Errors:  validate: a model that is neither .cfg nor .onnx, a .cfg without weights or an .onnx with
//          them, a class name without a names file, an empty class entry;
//          open: a missing or unreadable model/weights/names file, a network OpenCV cannot load,
//          a .weights file whose length does not fit the cfg (OpenCV's importer does not check: a
//          truncated file would load with garbage weights), an empty line inside the names file,
//          a class index out of range of the names file or a name not in it;
//          process: a non-8-bit image, an output whose shape does not fit the decoding, a network
//          with more classes than the names file names, a class filter index >= its class count.
//
//   - id: detector
//     stage: detect.dnn
//     params: {model: models/yolov3.cfg, weights: models/yolov3.weights, names: models/coco.names,
//              score_threshold: 0.5, nms_threshold: 0.4, classes: [person]}
//     inputs: {image: camera.image}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::detect {

class DnnDetector final : public Stage {
 public:
  static constexpr std::string_view kName = "detect.dnn";
  static constexpr std::string_view kSummary =
      "YOLO object detection with OpenCV DNN (Darknet cfg+weights or ONNX), confidence, class filter, NMS";
  static constexpr InputPort<Image> kImage{"image", "8-bit BGR image"};
  static constexpr OutputPort<Detections> kDetections{"detections",
                                                      "boxes in image pixels, highest score first"};

  struct Params {
    std::string model;
    std::string weights;
    std::string names;
    int input_width = 416;
    int input_height = 416;
    double scale = 1.0 / 255.0;
    std::vector<double> mean = {0.0, 0.0, 0.0};
    bool swap_rb = true;
    std::string resize = "stretch";
    int pad_value = 127;
    std::string decoding = "auto";
    double score_threshold = 0.5;
    std::vector<std::string> classes = {};
    double nms_threshold = 0.4;
    bool nms_per_class = true;
    int max_detections = 100;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kImage).output(kDetections)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("frames_with_detection_count", "count", MetricGoal::kNone, "frames with at least one detection")
        .metric("detections_count", "count", MetricGoal::kNone, "detections over all frames")
        .metric("forward_ms_mean", "ms", MetricGoal::kLower, "mean time of the network's forward pass per frame");
  }
  explicit DnnDetector(const Params& params);
  void open(const OpenContext& ctx) override;
  // A runtime profile's thresholds (score_threshold, nms_threshold: the reconfigurable ones), from
  // the next frame on; the network stays loaded.
  void reconfigure(const OpenContext& ctx, const Params& params);
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // The detection itself on an 8-bit BGR image, after open() (exposed for tests and the benchmark).
  Detections detect(const cv::Mat& bgr);
  const std::vector<std::string>& class_names() const { return names_; }

 private:
  // Where the network input sits in the image: image = (net - offset) / factor, per axis.
  struct Mapping {
    double factor_x = 1, factor_y = 1, offset_x = 0, offset_y = 0;
  };
  void make_blob(const cv::Mat& bgr, Mapping& mapping);
  void decode(const cv::Mat& output, const std::string& output_name, const Mapping& mapping,
              const cv::Size& image_size);
  bool class_selected(int class_index) const;

  Params params_;
  std::string decoding_;  // yolo or yolo_raw (auto resolved)
  cv::dnn::Net net_;
  std::vector<std::string> output_names_;
  std::vector<std::string> names_;
  std::vector<int> selected_;  // class filter as indices; empty = every class
  // Scratch buffers reused across frames.
  cv::Mat resized_, letterboxed_, blob_;
  std::vector<cv::Mat> outputs_;
  std::vector<cv::Rect2d> boxes_;
  std::vector<float> scores_;
  std::vector<int> labels_;
  std::uint64_t frames_ = 0, frames_with_detection_ = 0, detections_ = 0;
  double forward_ms_total_ = 0;
};

}  // namespace visionpipe::detect
