#include "video.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/imgproc.hpp>

namespace visionpipe::io {

void Video::Params::declare(ParamBinder<Params>& b) {
  b.field("path", &Params::path, "video file to read (set this or `device`)").path().deprecated_alias("file");
  b.field("device", &Params::device, "camera index to open, -1 = none (set this or `path`)").range(-1, 1000);
  b.field("color", &Params::color, "8-bit BGR frames, or 8-bit gray").choices({"color", "gray"});
  b.field("camera", &Params::camera, "camera name stored in every image");
  b.field("max_frames", &Params::max_frames, "stop after this many frames, 0 = until the video ends").min(0);
  b.field("allow_empty", &Params::allow_empty,
          "a source that yields no frame at all is a warning, not an error (e.g. a possibly empty recording)");
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (!p.path.empty() && p.device >= 0)
      issues.push_back({"device", "set either `path` or `device`, not both"});
    else if (p.path.empty() && p.device < 0)
      issues.push_back({"path", "set `path` (a video file) or `device` (a camera index)"});
  });
}

std::string Video::source_name() const {
  return params_.path.empty() ? "camera " + std::to_string(params_.device) : "'" + params_.path + "'";
}

void Video::open(const OpenContext&) {
  if (!params_.path.empty()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(params_.path, ec))
      VP_THROW("video file '" << params_.path << "' does not exist or is not a file");
  }
  bool opened = false;
  try {
    opened = params_.path.empty() ? capture_.open(params_.device) : capture_.open(params_.path);
  } catch (const cv::Exception& e) {
    VP_THROW("cannot open " << source_name() << ": " << e.err);
  }
  if (!opened || !capture_.isOpened())
    VP_THROW("cannot open " << source_name()
                            << (params_.path.empty() ? ": no such camera, or it is busy"
                                                     : ": no video backend can decode it"));
  const double fps = capture_.get(cv::CAP_PROP_FPS);
  frame_period_ns_ = fps > 0 ? std::max<std::int64_t>(1, std::llround(1e9 / fps)) : 1;
  opened_at_ = std::chrono::steady_clock::now();
  frames_emitted_ = 0;
  last_timestamp_ns_ = 0;
}

void Video::process(ProcessContext& ctx) {
  if (params_.max_frames > 0 && frames_emitted_ >= static_cast<std::uint64_t>(params_.max_frames)) {
    ctx.end_of_stream();
    return;
  }
  // The position before decoding is the frame's own time: after read() OpenCV's FFmpeg backend
  // reports the next frame's position, and 0 after the last frame.
  const double position_ms = params_.path.empty() ? 0.0 : capture_.get(cv::CAP_PROP_POS_MSEC);
  bool got = false;
  try {
    got = capture_.read(decoded_);
  } catch (const cv::Exception& e) {
    VP_THROW("frame " << ctx.frame_index() << ": cannot decode " << source_name() << ": " << e.err);
  }
  // A file's end and a camera that stops delivering both end the stream; before the first frame
  // that is a source with nothing in it, which must not pass for an empty but successful run.
  if (!got || decoded_.empty()) {
    if (frames_emitted_ == 0) {
      const std::string what = (params_.path.empty() ? "" : "video file ") + source_name() +
                               " yields no frame: " +
                               (params_.path.empty() ? "the camera delivered nothing"
                                                     : "a backend opened it but decodes nothing (not a video, or empty)");
      if (!params_.allow_empty) VP_THROW(what << "; set allow_empty: true if an empty source is expected");
      ctx.log(LogLevel::kWarning, what + " (allow_empty: true)");
    }
    ctx.end_of_stream();
    return;
  }
  std::int64_t timestamp_ns = 0;
  if (params_.path.empty()) {
    timestamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - opened_at_).count();
  } else {
    timestamp_ns = std::llround(position_ms * 1e6);
  }
  // Keep timestamps strictly increasing even when a backend reports no or a stale position.
  if (frames_emitted_ > 0 && timestamp_ns <= last_timestamp_ns_) timestamp_ns = last_timestamp_ns_ + frame_period_ns_;
  last_timestamp_ns_ = timestamp_ns;
  ctx.set_timestamp_ns(timestamp_ns);

  // Downstream stages share the emitted Mat, so the capture must never decode into it again:
  // either convert into a new Mat (decoded_ stays a reused scratch buffer) or hand decoded_ over
  // and let the next read() allocate a fresh one.
  cv::Mat frame;
  if (params_.color == "gray" && decoded_.channels() != 1) {
    cv::cvtColor(decoded_, frame, decoded_.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  } else if (params_.color == "color" && decoded_.channels() == 1) {
    cv::cvtColor(decoded_, frame, cv::COLOR_GRAY2BGR);
  } else {
    frame = decoded_;
    decoded_ = cv::Mat();
  }
  ctx.put(kImage, Image{std::move(frame), params_.camera});
  ++frames_emitted_;
}

void Video::close() { capture_.release(); }

Metrics Video::metrics() const {
  return {{{"frames_count", static_cast<double>(frames_emitted_)}}};
}

}  // namespace visionpipe::io
