// Internal to the core: Chrome Trace Event JSON (opens in Perfetto and chrome://tracing), streamed
// to a temporary file beside the target as events happen, so memory stays flat on a long run, and
// renamed into place by finish(), so the file is valid JSON whether the run succeeded or failed.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <string>

namespace visionpipe::core::internal {

class TraceWriter {
 public:
  using Clock = std::chrono::steady_clock;

  // Opens the temporary file; throws visionpipe::Error when it cannot be created.
  TraceWriter(std::filesystem::path target, Clock::time_point origin, std::string process_name);
  ~TraceWriter();  // removes the temporary file when finish() was not reached
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  // One "X" (complete) event: name = node id, cat = stage name, args {frame} or {phase}.
  void complete_event(const std::string& node_id, const std::string& stage, Clock::time_point start,
                      Clock::time_point end, std::optional<std::uint64_t> frame,
                      const char* phase = nullptr);
  // Closes the JSON document and renames the file into place; throws visionpipe::Error on failure.
  void finish();

 private:
  int thread_index();

  std::filesystem::path target_;
  std::filesystem::path temporary_;
  Clock::time_point origin_;
  std::mutex mutex_;
  std::ofstream out_;
  bool first_event_ = true;
  bool finished_ = false;
  std::uint64_t generation_;   // tells this writer's thread indices from an earlier run's
  std::atomic<int> next_thread_index_{1};
};

}  // namespace visionpipe::core::internal
