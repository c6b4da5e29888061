// io.tum_rgbd_writer — writes colour and registered depth images in the TUM RGB-D benchmark's
// layout, the one io.tum_rgbd reads.
//
// Purpose: a recording any RGB-D tool reads (the TUM tools, ORB-SLAM, Open3D), and a round trip
//          for io.tum_rgbd: a synthetic scene exported this way and read back is the same
//          localization, to the depth's 16-bit steps (two-robots-tum*.yaml).
// Layout:  <folder>/rgb/<t>.png     the colour image (8-bit, as it arrives: BGR or grey)
//          <folder>/depth/<t>.png   the depth, 16-bit: round(z * depth_scale), 0 = no measurement
//                                   (5000 per metre in the TUM files: steps of 0.2 mm, at most
//                                   13.107 m; a depth beyond is written as 0 and counted)
//          <folder>/rgb.txt, depth.txt  "# ..." header lines, then "t rgb/<t>.png" per frame
//          <t> = the packet's timestamp in seconds with 6 decimals (as the benchmark's names). The
//          depth must be registered to the colour image (the benchmark's are, 1:1 per pixel; e.g.
//          depth.at_detections' aligned_depth): same size, asked of both inputs. Images are written
//          atomically as they come; the two lists at close(), so a folder that io.tum_rgbd accepts
//          is a whole recording.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe io.tum_rgbd_writer`.
// Errors:  process (name the frame): a depth image that is not CV_32FC1 or not the colour image's
//          size, a colour image that is not 8-bit with 1 or 3 channels, two frames with one
//          timestamp (their files would collide), a file that cannot be written.
//
//   - id: record
//     stage: io.tum_rgbd_writer
//     params: {folder: recording}
//     inputs: {rgb: scene.image.0, depth: locate.aligned_depth}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::io {

class TumRgbdWriter final : public Stage {
 public:
  static constexpr std::string_view kName = "io.tum_rgbd_writer";
  static constexpr std::string_view kSummary =
      "writes colour and registered depth images as a TUM RGB-D recording (rgb/, depth/, rgb.txt, depth.txt)";
  static constexpr InputPort<Image> kRgb{"rgb", "colour image, 8-bit BGR or grey"};
  static constexpr InputPort<Image> kDepth{"depth", "depth registered to the colour image, CV_32FC1 metres, 0 = none"};

  struct Params {
    std::string folder = "tum_rgbd";
    double depth_scale = 5000;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}
        .input(kRgb)
        .input(kDepth)
        .metric("frames_written_count", "count", MetricGoal::kNone, "colour + depth pairs written")
        .metric("depth_out_of_range_count", "count", MetricGoal::kLower,
                "depth pixels beyond 65535 / depth_scale metres, written as 0 (no measurement)");
  }
  explicit TumRgbdWriter(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  Metrics metrics() const override;

 private:
  Params params_;
  std::vector<std::string> rgb_rows_, depth_rows_;
  std::string last_stamp_;  // the previous frame's time as written (its files' name)
  std::uint64_t frames_ = 0, out_of_range_ = 0;
};

}  // namespace visionpipe::io
