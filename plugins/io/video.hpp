// io.video — reads frames from a video file or a camera with cv::VideoCapture.
//
// Purpose: the source for recorded videos and live cameras. Set exactly one of `path` (a video
//          file, a path resolved like every path parameter, relative to the pipeline file) or
//          `device` (a camera index, as in cv::VideoCapture(0)); two parameters instead of one
//          string so that a file named "0" and camera 0 cannot be confused.
//          Timestamps: for a file, the position of the frame in the video (CAP_PROP_POS_MSEC read
//          before decoding it: 0 for the first frame); for a camera, the time since open() on
//          the steady clock (cameras rarely report one). Always strictly increasing: a position
//          that does not advance is replaced by the previous one plus one frame period.
//          Every image's camera is the `camera` parameter.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe io.video`.
// Errors:  open: the file is missing or no backend can open it, the camera cannot be opened
//          (both name the source). process: the source yields no frame at all (a file a
//          backend opens but cannot decode, an empty video, a silent camera; names the source)
//          unless allow_empty. A stage parameter rather than a run option: only this node knows
//          that its source may legitimately be empty (e.g. a recording of an idle camera), and
//          the other sources of the pipeline keep their check.
//
//   - id: video
//     stage: io.video
//     params: {path: clips/street.avi, color: gray}
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include <opencv2/videoio.hpp>
#include <visionpipe/visionpipe.hpp>

namespace visionpipe::io {

class Video final : public Stage {
 public:
  static constexpr std::string_view kName = "io.video";
  static constexpr std::string_view kSummary = "reads frames from a video file or a camera (cv::VideoCapture)";
  static constexpr OutputPort<Image> kImage{"image", "the decoded frame"};

  struct Params {
    std::string path;
    int device = -1;
    std::string color = "color";
    std::string camera;
    int max_frames = 0;
    bool allow_empty = false;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.output(kImage)
        .metric("frames_count", "count", MetricGoal::kNone, "frames read");
  }
  explicit Video(const Params& params) : params_(params) {}

  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  Metrics metrics() const override;

 private:
  std::string source_name() const;

  Params params_;
  cv::VideoCapture capture_;
  cv::Mat decoded_;  // what read() decodes into; scratch when converting, else handed on
  std::chrono::steady_clock::time_point opened_at_;
  std::uint64_t frames_emitted_ = 0;
  std::int64_t last_timestamp_ns_ = 0;
  std::int64_t frame_period_ns_ = 1;  // from the container's frame rate; for the fallback only
};

}  // namespace visionpipe::io
