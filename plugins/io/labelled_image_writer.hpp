// io.labelled_image_writer — writes images with their ground truth as a data set that
// io.labelled_images reads back.
//
// Purpose: keep a rendered or filtered labelled set (e.g. sim.detection_samples) on disk, to train
//          or test on it later or with other tools. Two layouts:
//            - frames: <directory>/<name>.png and <directory>/<name>.txt, a darknet/YOLO label file
//              with one line "class cx cy w h" per truth box (normalised to [0, 1] by the image size,
//              class = the box's label, 10 significant digits). Boxes are clipped to the image; a box
//              with nothing inside the image is dropped (both counted).
//            - crops:  a truth with at least one box is a positive, written to <directory>/pos/,
//              one without boxes a negative, written to <directory>/neg/.
//          At close it writes <directory>/list.txt (one line per image, the list format of
//          io.labelled_images: "<file>" for frames, "<file> positive|negative" for crops) and, when
//          `names` is set, <directory>/obj.names. Every file is written atomically (temporary name,
//          then rename), so a failed run never leaves half a file.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe io.labelled_image_writer`.
// Errors:  process: an empty or non-8-bit image, a truth label < 0 (or >= the number of `names`
//          when set), a file that cannot be written (each names the frame and the file).
//
//   - id: save
//     stage: io.labelled_image_writer
//     params: {directory: synthetic-crops, layout: crops}
//     inputs: {image: samples.image, truth: samples.truth}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::io {

class LabelledImageWriter final : public Stage {
 public:
  static constexpr std::string_view kName = "io.labelled_image_writer";
  static constexpr std::string_view kSummary =
      "writes images + ground truth as a labelled set (YOLO frames or pos/neg crops) io.labelled_images reads";
  static constexpr InputPort<Image> kImage{"image", "the image to write (8-bit)"};
  static constexpr InputPort<Detections> kTruth{"truth", "its ground truth, boxes in pixels"};

  struct Params {
    std::string directory = "dataset";
    std::string layout = "frames";
    std::string filename = "{index:06}.png";
    std::vector<std::string> names;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kImage).input(kTruth)
        .metric("images_written_count", "count", MetricGoal::kNone, "images written")
        .metric("positives_written_count", "count", MetricGoal::kNone, "positive crops written")
        .metric("negatives_written_count", "count", MetricGoal::kNone, "negative crops written")
        .metric("boxes_written_count", "count", MetricGoal::kNone, "boxes written to the labels")
        .metric("boxes_clipped_count", "count", MetricGoal::kNone, "boxes clipped to the image")
        .metric("boxes_dropped_count", "count", MetricGoal::kNone, "boxes dropped: outside the image");
  }
  explicit LabelledImageWriter(const Params& params);

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  Metrics metrics() const override;

 private:
  Params params_;
  std::string extension_;
  std::vector<std::uint8_t> encoded_;  // scratch, reused across frames
  std::string list_;                   // list.txt, written at close
  bool opened_ = false;
  std::uint64_t images_ = 0, positives_ = 0, negatives_ = 0, boxes_ = 0, clipped_ = 0, dropped_ = 0;
};

}  // namespace visionpipe::io
