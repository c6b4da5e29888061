#include "playback.hpp"

namespace visionpipe::view {

namespace {
constexpr std::chrono::milliseconds kPoll{100};
}

void Playback::pause() {
  std::lock_guard lock(mutex_);
  paused_ = true;
  changed_.notify_all();
}

void Playback::resume() {
  std::lock_guard lock(mutex_);
  paused_ = false;
  step_pending_ = false;
  changed_.notify_all();
}

void Playback::step() {
  std::lock_guard lock(mutex_);
  paused_ = true;
  step_pending_ = true;
  changed_.notify_all();
}

void Playback::quit() {
  std::lock_guard lock(mutex_);
  quit_ = true;
  changed_.notify_all();
}

void Playback::toggle_pause() {
  std::lock_guard lock(mutex_);
  paused_ = !paused_;
  step_pending_ = false;
  changed_.notify_all();
}

std::chrono::steady_clock::duration Playback::wait_while_paused(const std::function<bool()>& stop) {
  const auto started = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_);
  while (paused_ && !step_pending_ && !quit_ && !stop()) changed_.wait_for(lock, kPoll);
  step_pending_ = false;
  return std::chrono::steady_clock::now() - started;
}

void Playback::wait_for_quit(const std::function<bool()>& stop) {
  std::unique_lock lock(mutex_);
  while (!quit_ && !stop()) changed_.wait_for(lock, kPoll);
}

bool Playback::quit_requested() const {
  std::lock_guard lock(mutex_);
  return quit_;
}

bool Playback::paused() const {
  std::lock_guard lock(mutex_);
  return paused_;
}

std::string Playback::state() const {
  std::lock_guard lock(mutex_);
  if (quit_) return "quitting";
  if (step_pending_) return "stepping";
  return paused_ ? "paused" : "playing";
}

}  // namespace visionpipe::view
