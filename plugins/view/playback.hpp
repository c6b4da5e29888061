// What the viewer's keys and buttons do to the stream, shared by view.window and view.web: pause
// (the sink blocks in process() while paused, which back-pressures the whole graph), step (one
// more frame through, then paused again), resume, quit (the sink ends the run cleanly with
// ProcessContext::end_run()). Thread-safe: the GUI or HTTP threads press, process() waits.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>

namespace visionpipe::view {

class Playback {
 public:
  explicit Playback(bool start_paused) : paused_(start_paused) {}

  void pause();
  void resume();
  // While paused: one more frame goes through. While playing: pauses after the next frame.
  void step();
  void quit();
  void toggle_pause();

  // Called by process() once its frame is shown: returns at once when playing; while paused,
  // blocks until a step, resume or quit, or until `stop()` (polled every 100 ms) is true. Returns
  // the time it blocked.
  std::chrono::steady_clock::duration wait_while_paused(const std::function<bool()>& stop);
  // Waits until quit, or until `stop()` is true (a sink holding its view open at the end).
  void wait_for_quit(const std::function<bool()>& stop);

  bool quit_requested() const;
  bool paused() const;
  std::string state() const;  // "playing", "paused", "stepping", "quitting"

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  bool paused_;
  bool step_pending_ = false;
  bool quit_ = false;
};

}  // namespace visionpipe::view
