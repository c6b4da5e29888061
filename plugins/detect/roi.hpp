// detect.roi — a region of interest: a fixed rectangle, or a box around the best detection.
//
// Purpose: the ROI the static-target paper's two improved methods work in (ROI matching: the
//          matcher's region; pixel offset: where the circle is searched, whose top-left corner is
//          the pixel offset). Always clipped to the image (ROI ∩ image).
//          mode fixed:      `rect` [x, y, width, height], every frame.
//          mode detection:  around the highest-scoring detection: either a rectangle of `size_px`
//                           [width, height] centred on it (the paper uses 600 x 400), or its box
//                           grown by `margin` on every side (px, or % of the box's width/height).
//                           No detection this frame: an empty ROI (consumers treat it as "no target").
//          Detections are in full-image pixels; the ROI's camera is the image's.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe detect.roi`.
// Errors:  validate: rect of wrong length or with width/height <= 0 in mode fixed, size_px of the
//          wrong length or negative, size_px together with a non-zero margin; process: mode
//          detection without a detections packet (not connected), detections for another camera,
//          detections in ROI-local coordinates (their image size differs from the image's).
//
//   - id: roi_left
//     stage: detect.roi
//     params: {mode: detection, margin: 30, margin_unit: pct}
//     inputs: {image: rectify.left, detections: locate_left.detections}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <visionpipe/geometry_types.hpp>
#include <visionpipe/visionpipe.hpp>


namespace visionpipe::detect {

class RoiStage final : public Stage {
 public:
  static constexpr std::string_view kName = "detect.roi";
  static constexpr std::string_view kSummary =
      "region of interest: a fixed rectangle or a box around the best detection, clipped to the image";
  static constexpr InputPort<Image> kImage{"image", "the image the ROI is for"};
  static constexpr InputPort<Detections> kDetections{"detections", "targets, full-image pixels (mode detection)", false};
  static constexpr OutputPort<Roi> kRoi{"roi", "the region, clipped to the image"};

  struct Params {
    std::string mode = "detection";
    std::vector<int> rect{0, 0, 0, 0};
    double margin = 20.0;
    std::string margin_unit = "px";
    std::vector<int> size_px{0, 0};
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kImage).input(kDetections).output(kRoi)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("empty_count", "count", MetricGoal::kNone, "frames whose region of interest was empty");
  }
  explicit RoiStage(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // The unclipped rectangle around one box (exposed for tests).
  cv::Rect around(const cv::Rect2d& box) const;

 private:
  Params params_;
  std::uint64_t frames_ = 0, empty_ = 0;
};

}  // namespace visionpipe::detect
