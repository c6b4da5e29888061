// image.resize — scales an image by a factor or to a size.
//
// Purpose: make images smaller (faster downstream stages) or larger. Either `scale` multiplies
//          both sides, or `width`/`height` set the size: when only one of them is set (the other
//          0) the other follows from the aspect ratio. Setting `scale` together with width/height
//          is refused. scale 1 with no size passes the same packet on, without a copy.
//          The output keeps the input's camera; `area` interpolation is the best for shrinking.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe image.resize`.
//
//   - id: small
//     stage: image.resize
//     params: {scale: 0.5, interpolation: area}
//     inputs: {image: camera.image}
#pragma once

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::image {

class Resize final : public Stage {
 public:
  static constexpr std::string_view kName = "image.resize";
  static constexpr std::string_view kSummary = "scales an image by a factor or to a width/height";
  static constexpr InputPort<Image> kIn{"image", "any image"};
  static constexpr OutputPort<Image> kOut{"image", "the resized image"};

  struct Params {
    double scale = 1.0;
    int width = 0;
    int height = 0;
    std::string interpolation = "linear";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() { return Contract{}.input(kIn).output(kOut); }
  explicit Resize(const Params& params);
  void process(ProcessContext& ctx) override;

  // The output size for an input of `in` pixels (exposed for tests).
  cv::Size output_size(cv::Size in) const;

 private:
  Params params_;
  int interpolation_flag_ = 0;
};

}  // namespace visionpipe::image
