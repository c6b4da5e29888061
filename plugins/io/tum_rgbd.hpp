// io.tum_rgbd — replays a TUM RGB-D recording: colour and depth images paired by time.
//
// Purpose: the source for the TUM RGB-D benchmark's layout:
//            <folder>/rgb.txt     "timestamp filename" per line (seconds), images in rgb/
//            <folder>/depth.txt   the same for the 16-bit depth PNGs in depth/
//          ('#' lines are comments). The two cameras are not synchronised, so colour and depth
//          are associated as the benchmark's associate.py does: every (rgb, depth) pair closer
//          than `tolerance_ms` is a candidate, the closest candidates are taken first, each
//          frame used at most once; pairs come in rgb time order and are stamped with the rgb
//          timestamp. Frames left without a partner are skipped and counted (metrics, and a log
//          line at open). `start` / `limit` select pairs. Lists are read and associated, and every
//          selected file checked to exist, at open. A timed source.
//          The ground truth (groundtruth.txt) is io.pose_csv's `format: tum`.
// Output:  rgb: visionpipe::Image, camera "rgb", decoded as `color` says.
//          depth: visionpipe::Image, camera "depth", CV_32FC1 in metres: the PNG's 16-bit value
//          divided by `depth_scale` (5000 per metre in the TUM files); 0 = no measurement, as in
//          the file.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe io.tum_rgbd`.
// Errors:  open: a missing list, a malformed row or a timestamp that does not strictly increase
//          (file:line), no pair at all, a listed file that does not exist, start past the last
//          pair. process: an unreadable image, a depth image that is not 16-bit single-channel, or
//          of another size than its rgb image (names the files and the frame).
//
//   - id: tum
//     stage: io.tum_rgbd
//     params: {folder: rgbd_dataset_freiburg1_xyz}
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

#include "text_table.hpp"

namespace visionpipe::io {

class TumRgbd final : public Stage {
 public:
  static constexpr std::string_view kName = "io.tum_rgbd";
  static constexpr std::string_view kSummary =
      "replays a TUM RGB-D recording (rgb.txt, depth.txt): colour + depth in metres, associated by time";
  static constexpr OutputPort<Image> kRgb{"rgb", "colour image (camera \"rgb\"), at its timestamp"};
  static constexpr OutputPort<Image> kDepth{"depth",
                                            "depth image associated with it (camera \"depth\"), CV_32FC1 metres, 0 = none"};

  struct Params {
    std::string folder;
    std::string color = "color";
    double tolerance_ms = 20.0;
    double depth_scale = 5000.0;
    int start = 0;
    int limit = 0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.output(kRgb).output(kDepth).timed_source()
        .metric("frames_count", "count", MetricGoal::kNone, "rgb + depth pairs emitted")
        .metric("rgb_unpaired_count", "count", MetricGoal::kNone, "rgb frames without a depth frame within tolerance")
        .metric("depth_unpaired_count", "count", MetricGoal::kNone, "depth frames without an rgb frame within tolerance");
  }
  explicit TumRgbd(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  std::optional<std::int64_t> next_timestamp_ns() override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  struct Pair {
    TimedFile rgb, depth;
  };
  // associate.py's matching: candidates closer than tolerance_ns, closest first, each row used
  // once; the pairs in rgb order. Exposed for tests.
  static std::vector<Pair> associate(const std::vector<TimedFile>& rgb, const std::vector<TimedFile>& depth,
                                     std::int64_t tolerance_ns);

 private:
  Params params_;
  std::vector<Pair> pairs_;  // selected
  size_t next_ = 0;
  std::uint64_t emitted_ = 0;
  std::uint64_t rgb_unpaired_ = 0;
  std::uint64_t depth_unpaired_ = 0;
};

}  // namespace visionpipe::io
