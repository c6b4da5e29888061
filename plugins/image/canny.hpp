// image.canny — Canny edge detector (cv::Canny).
//
// Purpose: an edge map, 255 on edges and 0 elsewhere, the same size as the input.
//          8-bit input with 1 or 3 channels; the output is 8-bit gray, with the input's camera.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe image.canny`.
// Errors:  process: an image that is not 8-bit (names the frame and the depth).
//
//   - id: edges
//     stage: image.canny
//     params: {low_threshold: 50, high_threshold: 150}
//     inputs: {image: gray.image}
#pragma once

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::image {

class Canny final : public Stage {
 public:
  static constexpr std::string_view kName = "image.canny";
  static constexpr std::string_view kSummary = "Canny edge detector: 8-bit edge map (255 = edge)";
  static constexpr InputPort<Image> kIn{"image", "8-bit image, gray or BGR"};
  static constexpr OutputPort<Image> kOut{"image", "edge map, CV_8UC1, 255 on edges"};

  struct Params {
    double low_threshold = 50.0;
    double high_threshold = 150.0;
    int aperture_size = 3;
    bool l2_gradient = false;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() { return Contract{}.input(kIn).output(kOut); }
  explicit Canny(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;

 private:
  Params params_;
};

}  // namespace visionpipe::image
