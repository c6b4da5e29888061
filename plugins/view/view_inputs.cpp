#include "view_inputs.hpp"

#include <chrono>
#include <cmath>

namespace visionpipe::view {

namespace {

template <class T>
std::vector<const T*> pointers(const ProcessContext& ctx, std::string_view port) {
  std::vector<const T*> out;
  for (const Packet& p : ctx.packets(port)) out.push_back(p.empty() ? nullptr : p.as<T>().get());
  return out;
}

}  // namespace

ViewFrame view_frame(const ProcessContext& ctx, std::string state) {
  ViewFrame f;
  f.images = pointers<Image>(ctx, kImages.name);
  f.detections = pointers<Detections>(ctx, kDetections.name);
  f.rois = pointers<Roi>(ctx, kRois.name);
  f.positions = pointers<Points3D>(ctx, kPositions.name);
  f.frame_index = ctx.frame_index();
  f.timestamp_ns = ctx.timestamp_ns();
  f.state = std::move(state);
  return f;
}

void ViewLoop::process(ProcessContext& ctx, const std::function<void(const cv::Mat&)>& show) {
  using Ms = std::chrono::duration<double, std::milli>;
  const auto t0 = std::chrono::steady_clock::now();
  const cv::Mat& view = composer_.compose(view_frame(ctx, playback_.state()));
  compose_ms_total_ += Ms(std::chrono::steady_clock::now() - t0).count();
  last_frame_index_ = ctx.frame_index();
  show(view);
  ++frames_shown_;
  paused_ms_ += Ms(playback_.wait_while_paused([&ctx] { return ctx.stop_requested(); })).count();
  if (playback_.quit_requested()) ctx.end_run();
}

void ViewLoop::add_metrics(Metrics& m) const {
  const double shown = static_cast<double>(frames_shown_.load());
  m.values["frames_shown_count"] = shown;
  m.values["compose_mean_ms"] = shown > 0 ? compose_ms_total_ / shown : std::nan("");
  m.values["paused_ms"] = paused_ms_;
}

}  // namespace visionpipe::view
