// detect.fuse_regions — regions two detectors agree on: the service-robot paper's Eq. 6.
//
// Purpose: the paper finds its plate by colour segmentation (regions A) and by shape-based matching
//          (regions B), compares their centres one by one and keeps an A region when its centre lies
//          within epsilon of some B region's centre; the other A regions are false detections
//          (section 2.3, Eq. 6: ROI = {A_i : exists B_j, |c(A_i) - c(B_j)| < epsilon}). Generic:
//          any two detection streams of one image (a colour and a shape detector, two cameras'
//          detectors after a warp, a detector and a tracker). Centre = the box's centre; the
//          distance is Euclidean, in pixels.
// Output:  detections: the A regions kept, as A gave them (box, score, label), in A's order.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe detect.fuse_regions`.
// Errors:  process (names the frame): A and B of different cameras or image sizes (when both say).
//
//   - id: plate
//     stage: detect.fuse_regions
//     params: {epsilon_px: 10}
//     inputs: {a: plate_colour.detections, b: plate_shape.detections}
#pragma once

#include <cstdint>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::detect {

class FuseRegions final : public Stage {
 public:
  static constexpr std::string_view kName = "detect.fuse_regions";
  static constexpr std::string_view kSummary =
      "regions of detector A kept where detector B has a region centred within epsilon (the paper's Eq. 6)";
  static constexpr InputPort<Detections> kA{"a", "regions A (the paper's colour regions): those kept are output"};
  static constexpr InputPort<Detections> kB{"b", "regions B (the paper's shape regions): confirm A regions"};
  static constexpr OutputPort<Detections> kDetections{"detections", "the A regions with a B centre within epsilon_px"};

  struct Params {
    double epsilon_px = 10;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kA).input(kB).output(kDetections)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("kept_count", "count", MetricGoal::kNone, "A regions kept (a B centre within epsilon_px)")
        .metric("dropped_count", "count", MetricGoal::kNone, "A regions dropped (no B centre within epsilon_px)")
        .metric("frames_with_region_count", "count", MetricGoal::kNone, "frames with at least one region kept");
  }
  explicit FuseRegions(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // The A regions with a B centre closer than epsilon (exposed for tests).
  static Detections fuse(const Detections& a, const Detections& b, double epsilon_px);

 private:
  Params params_;
  std::uint64_t frames_ = 0, kept_ = 0, dropped_ = 0, frames_with_region_ = 0;
};

}  // namespace visionpipe::detect
