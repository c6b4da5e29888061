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
// Ports:   in disparity (disparity)
// Params:  directory      output_path   folder, relative to the run's --output folder   default "."
//          filename       string        stem pattern: {index} / {index:06} = frame index;
//                                       the extension (.pfm/.png) is added              default "disparity_{index:06}"
//          format         enum          pfm | png | both                                default pfm
//          colormap       enum          turbo | jet | inferno | magma | plasma | viridis |
//                                       bone | gray                                     default turbo
//          max_disparity  double 0..1e5 top of the PNG scale (px); 0 = the map's range  default 0
//          every          int >= 1      write frames whose index is a multiple of this  default 1
// Errors:  process: the file cannot be written (names the file and the frame).
// Metrics: files_written_count.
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

  static Contract contract() { return Contract{}.input(kDisparity); }
  explicit DisparityWriter(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  std::uint64_t files_written_ = 0;
};

}  // namespace visionpipe::io
