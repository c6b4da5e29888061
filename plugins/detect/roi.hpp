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
// Ports:   in  image       (image)       the image the ROI is for (its size and camera)
//          in  detections  (detections)  optional; required in mode detection (full-image pixels)
//          out roi         (stereo.roi)  the rectangle, camera = the image's camera
// Params:  mode         enum      fixed | detection                                 default detection
//          rect         int_list  fixed: [x, y, width, height], px                  default [0, 0, 0, 0]
//          margin       double    [0, 1e5] detection: growth on each side           default 20
//          margin_unit  enum      px | pct (percent of the box's width / height)    default px
//          size_px      int_list  detection: [width, height] centred on the detection; [0, 0] = use
//                                 the margin instead                                default [0, 0]
// Errors:  validate: rect of wrong length or with width/height <= 0 in mode fixed, size_px of the
//          wrong length or negative, size_px together with a non-zero margin; process: mode
//          detection without a detections packet (not connected), detections for another camera,
//          detections in ROI-local coordinates (their image size differs from the image's).
// Metrics: frames_count, empty_count (frames with an empty ROI).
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

  static Contract contract() { return Contract{}.input(kImage).input(kDetections).output(kRoi); }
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
