// io.disparity_writer — writes disparity maps as PFM (Middlebury's float format) and/or as a
// colour-mapped PNG for people to look at.
//
// Purpose: keep a matcher's output. PFM: one-channel float ("Pf"), little-endian (scale -1), rows
//          bottom to top, exactly what Middlebury's tools read; pixels without a disparity are
//          written as +infinity (Middlebury's "no value"). PNG: disparities mapped linearly from
//          [min_disparity, min_disparity + num_disparities] of the map (or [0, max_disparity]
//          when set) through an OpenCV colour map; pixels without a disparity are black. Every
//          file is built in memory and renamed into place, so an interrupted run never leaves
//          half a file.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe io.disparity_writer`.
// Errors:  process: the file cannot be written (names the file and the frame).
//
//   - id: save_disparity
//     stage: io.disparity_writer
//     params: {directory: disparity, format: both}
//     inputs: {disparity: match.disparity}
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::io {

class DisparityWriter final : public Stage {
 public:
  static constexpr std::string_view kName = "io.disparity_writer";
  static constexpr std::string_view kSummary = "writes disparity maps as PFM (Middlebury) and/or colour-mapped PNG";
  static constexpr InputPort<Disparity> kDisparity{"disparity", "the map to write"};

  struct Params {
    std::string directory = ".";
    std::string filename = "disparity_{index:06}";
    std::string format = "pfm";
    std::string colormap = "turbo";
    double max_disparity = 0.0;
    int every = 1;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kDisparity)
        .metric("files_written_count", "count", MetricGoal::kNone, "disparity files written");
  }
  explicit DisparityWriter(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  std::uint64_t files_written_ = 0;
};

}  // namespace visionpipe::io
