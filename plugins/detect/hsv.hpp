// detect.hsv — colour segmentation: HSV thresholds, morphology, connected components → regions.
//
// Purpose: find colour marks (the service-robot paper's head marks and plate, the RoboCup ball) by
//          their colour: the BGR image is converted to HSV (OpenCV 8-bit: H in 0..179, S and V in
//          0..255), every pixel inside the H/S/V box (or inside an optional second box, e.g. for a
//          colour whose hue varies across the wrap-around) is kept, the mask is opened (removes
//          speckles smaller than the kernel) then closed (fills small holes and gaps), and each
//          8- (or 4-) connected component whose area is in [min_area_px, max_area_px] and whose fill
//          ratio (area / box area) is at least min_fill_ratio becomes one region. A hue range with
//          lo > hi wraps through 0: red is [170, 10] = 170..179 ∪ 0..10.
// Output:  a box is the component's pixel extent in the SDK convention (origin at the centre of
//          the top-left pixel: a region over columns x0..x1 spans x0-0.5..x1+0.5), highest score
//          first; `mask` is 255 on the pixels of the regions that were kept.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe detect.hsv`.
// Errors:  validate: a range that is not two numbers, lo > hi for S or V, second_saturation or
//          second_value without second_hue, even blur kernel, max_area_px < min_area_px;
//          process: an image that is not 8-bit with 3 or 4 channels.
//
//   - id: ball
//     stage: detect.hsv
//     params: {hue: [5, 35], saturation: [120, 255], value: [120, 255], min_area_px: 30, label_name: ball}
//     inputs: {image: camera.image}
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::detect {

class HsvSegment final : public Stage {
 public:
  static constexpr std::string_view kName = "detect.hsv";
  static constexpr std::string_view kSummary =
      "colour segmentation: HSV thresholds, morphology, connected components -> regions";
  static constexpr InputPort<Image> kImage{"image", "8-bit BGR image"};
  static constexpr OutputPort<Detections> kDetections{"detections", "one box per kept region, highest score first"};
  static constexpr OutputPort<Image> kMask{"mask", "8-bit mask, 255 = pixels of the kept regions"};

  struct Params {
    std::vector<int> hue = {5, 35};
    std::vector<int> saturation = {100, 255};
    std::vector<int> value = {100, 255};
    std::vector<int> second_hue = {};
    std::vector<int> second_saturation = {};
    std::vector<int> second_value = {};
    int blur_kernel_px = 0;
    int open_kernel_px = 3;
    int close_kernel_px = 5;
    std::string kernel_shape = "ellipse";
    int connectivity = 8;
    double min_area_px = 20.0;
    double max_area_px = 0.0;
    double min_fill_ratio = 0.0;
    int max_regions = 10;
    std::string score = "area";
    int label = 0;
    std::string label_name = "mark";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kImage).output(kDetections).output(kMask)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("frames_with_region_count", "count", MetricGoal::kNone, "frames with at least one region")
        .metric("regions_count", "count", MetricGoal::kNone, "regions found over all frames");
  }
  explicit HsvSegment(const Params& params);
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // The segmentation itself on an 8-bit BGR image (exposed for tests and the benchmark). `mask`
  // receives the kept regions (255), sized like the image.
  Detections detect(const cv::Mat& bgr, cv::Mat& mask);

 private:
  Params params_;
  // Per 8-bit H, S and V value: bit 0 = inside the first box's range, bit 1 = inside the second's.
  std::array<std::uint8_t, 256> hue_bits_{}, saturation_bits_{}, value_bits_{};
  cv::Mat open_kernel_, close_kernel_;
  // Scratch buffers reused across frames.
  cv::Mat smoothed_, hsv_, thresholded_, morph_, closed_, labels_, stats_, centroids_;
  std::uint64_t frames_ = 0, frames_with_region_ = 0, regions_ = 0;
};

}  // namespace visionpipe::detect
