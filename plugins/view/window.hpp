// view.window — shows the live view (compose.hpp: tiled images, overlays, frame index and time) in
// an OpenCV HighGUI window, for debugging a pipeline while it runs.
//
// Keys (in the window): space pauses / resumes, n steps one frame while paused, q or Esc ends the
// run cleanly (ProcessContext::end_run(): the frames in flight finish, every stage is closed, the
// run succeeds); closing the window does the same. While paused the sink blocks in process(),
// which back-pressures the whole graph. Ctrl-C in the terminal stops the run as ever, paused or not.
// All HighGUI calls are made on the stage's own GUI thread (HighGUI's Qt backend must see one
// thread), which keeps the window responsive between frames; process() composes the frame on the
// pipeline's thread and hands it over (latest frame wins).
// Needs a display: without one (DISPLAY unset, or no X server answers) open() fails with an error
// naming the stage and pointing to view.web. With `hold_at_end` the window stays after the last
// frame until q, Esc or Ctrl-C.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe view.window`.
//
//   - id: view
//     stage: view.window
//     inputs: {images: [scene.image.0, scene.image.1], detections: [scene.boxes.0]}
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

#include <visionpipe/visionpipe.hpp>

#include "view_inputs.hpp"

namespace visionpipe::view {

class WindowView final : public Stage {
 public:
  static constexpr std::string_view kName = "view.window";
  static constexpr std::string_view kSummary =
      "shows the live view (tiled images and overlays) in a HighGUI window; keys pause, step and quit";

  struct Params : ComposeOptions {
    std::string title;
    bool start_paused = false;
    bool hold_at_end = false;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return view_contract()
        .metric("keys_count", "count", MetricGoal::kNone, "keys pressed in the window");
  }

  explicit WindowView(const Params& params);
  ~WindowView() override;
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  void close() override;
  Metrics metrics() const override;

 private:
  void gui_loop();
  void stop_gui();
  void rethrow_gui_failure();

  Params params_;
  ViewLoop loop_;
  const OpenContext* open_context_ = nullptr;
  std::string title_;

  std::thread gui_thread_;
  std::mutex mutex_;  // guards the members below
  std::condition_variable gui_ready_;
  cv::Mat pending_;  // the newest frame the GUI thread has not shown yet
  bool window_open_ = false, gui_done_ = false, closing_ = false;
  std::exception_ptr gui_failure_;

  std::atomic<std::uint64_t> keys_{0};
};

}  // namespace visionpipe::view
