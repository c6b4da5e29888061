// image.convert — converts an image to gray or to BGR colour.
//
// Purpose: give downstream stages the channel layout they expect. 1-, 3- (BGR) and 4-channel (BGRA)
//          inputs are accepted; an image already in the requested layout is passed on as the same
//          packet, without a copy. Depth is kept.
//          The output keeps the input's camera.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe image.convert`.
// Errors:  process: an image with another number of channels (names the frame).
//
//   - id: gray
//     stage: image.convert
//     params: {to: gray}
//     inputs: {image: video.image}
#pragma once

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::image {

class Convert final : public Stage {
 public:
  static constexpr std::string_view kName = "image.convert";
  static constexpr std::string_view kSummary = "converts an image to gray or BGR";
  static constexpr InputPort<Image> kIn{"image", "1, 3 (BGR) or 4 (BGRA) channels"};
  static constexpr OutputPort<Image> kOut{"image", "the converted image"};

  struct Params {
    std::string to = "gray";
    static void declare(ParamBinder<Params>& b) {
      b.field("to", &Params::to, "channel layout of the output").choices({"gray", "bgr"});
    }
  };

  static Contract contract() { return Contract{}.input(kIn).output(kOut); }
  explicit Convert(const Params& params) : to_gray_(params.to == "gray") {}
  void process(ProcessContext& ctx) override;

 private:
  bool to_gray_;
};

}  // namespace visionpipe::image
