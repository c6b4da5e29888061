// The ports and composition parameters view.window and view.web share, and the one place a call's
// packets become a ViewFrame (compose.hpp).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

#include "compose.hpp"
#include "playback.hpp"

namespace visionpipe::view {

inline constexpr InputPort<Image> kImages{
    .name = "images", .doc = "the images to show, one tile each, in the order connected", .array = true};
inline constexpr InputPort<Detections> kDetections{
    .name = "detections", .doc = "boxes drawn on the tile of their camera", .required = false, .array = true};
inline constexpr InputPort<Roi> kRois{
    .name = "rois", .doc = "regions of interest drawn on the tile of their camera", .required = false, .array = true};
inline constexpr InputPort<Points3D> kPositions{
    .name = "positions",
    .doc = "positions drawn on the tile of their frame (projected with positions_intrinsics, else listed)",
    .required = false,
    .array = true};

// The ports, and the metrics ViewLoop reports.
inline Contract view_contract() {
  return Contract{}
      .input(kImages)
      .input(kDetections)
      .input(kRois)
      .input(kPositions)
      .metric("frames_shown_count", "count", MetricGoal::kNone, "frames composed and shown")
      .metric("compose_mean_ms", "ms", MetricGoal::kLower, "mean time to compose a frame (on the pipeline's thread)")
      .metric("paused_ms", "ms", MetricGoal::kNone, "time the stream was held paused");
}

// The composition parameters, declared by each sink's Params (which derives from ComposeOptions).
template <class P>
void declare_compose_params(ParamBinder<P>& b) {
  b.template field<std::vector<std::string>>("labels", &P::labels,
                                             "tile labels in image order (default: each image's camera)");
  b.template field<int>("columns", &P::columns, "tiles per row (0: the smallest square grid)").range(0, 64);
  b.template field<int>("tile_width", &P::tile_width, "width of each tile (0: the first image's width)")
      .range(0, 8192)
      .unit("px");
  b.template field<std::vector<double>>("positions_intrinsics", &P::positions_intrinsics,
                                        "fx, fy, cx, cy to project positions into their tile (empty: listed as text)")
      .unit("px")
      .check({"empty or 4 values", [](const ParamValue& v) -> std::string {
                const auto* l = std::get_if<std::vector<double>>(&v);
                if (l && !l->empty() && l->size() != 4)
                  return "must be empty or fx, fy, cx, cy (4 values), got " + std::to_string(l->size());
                return {};
              }});
}

// This call's packets, pointing into the context (valid during process()).
ViewFrame view_frame(const ProcessContext& ctx, std::string state);

// What both sinks do in process() around their own way of showing a frame: compose it (timed),
// hand it to `show`, wait while paused, end the run once quit is pressed; and the metrics of that.
class ViewLoop {
 public:
  ViewLoop(const ComposeOptions& options, bool start_paused) : composer_(options), playback_(start_paused) {}

  Playback& playback() { return playback_; }
  const Playback& playback() const { return playback_; }
  // `show` gets the composed view, valid during the call only.
  void process(ProcessContext& ctx, const std::function<void(const cv::Mat&)>& show);
  // frames_shown_count, compose_mean_ms, paused_ms.
  void add_metrics(Metrics& m) const;
  std::uint64_t frames_shown() const { return frames_shown_.load(); }
  std::uint64_t last_frame_index() const { return last_frame_index_.load(); }

 private:
  ViewComposer composer_;
  Playback playback_;
  std::atomic<std::uint64_t> frames_shown_{0}, last_frame_index_{0};  // read by the GUI / HTTP threads
  double compose_ms_total_ = 0, paused_ms_ = 0;
};

}  // namespace visionpipe::view
