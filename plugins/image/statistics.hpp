// image.statistics — intensity statistics of each image, as a metrics packet.
//
// Purpose: a cheap per-frame measurement (exposure drift, dropped frames, a blank camera) that a
//          metrics sink can tabulate. All channels are pooled: the figures are over every sample
//          of the image. Values are in the image's own units: digital numbers (DN) for integer
//          images, hence the _dn suffix.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe image.statistics`.
// Metrics packet per frame: mean_intensity_dn, stddev_intensity_dn (population), min_intensity_dn,
//          max_intensity_dn.
// Errors:  process: an empty image (names the frame).
//
//   - id: stats
//     stage: image.statistics
//     inputs: {image: gray.image}
#pragma once

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::image {

class Statistics final : public Stage {
 public:
  static constexpr std::string_view kName = "image.statistics";
  static constexpr std::string_view kSummary = "mean, stddev, min and max intensity of each image";
  static constexpr InputPort<Image> kIn{"image", "any non-empty image"};
  static constexpr OutputPort<Metrics> kOut{"metrics", "mean/stddev/min/max intensity in DN"};

  struct Params {
    static void declare(ParamBinder<Params>&) {}
  };

  static Contract contract() { return Contract{}.input(kIn).output(kOut); }
  explicit Statistics(const Params&) {}
  void process(ProcessContext& ctx) override;
};

}  // namespace visionpipe::image
