// `visionpipe run P.yaml`: validate, run over the stream of frames, report per-stage timing and
// write DIR/metrics.json and DIR/timing.json (also when the run failed or was interrupted).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <thread>

#include "cli.hpp"
#include "visionpipe/core/executor.hpp"

namespace visionpipe::cli {

namespace fs = std::filesystem;

namespace {

// A progress line on stderr ("frames 120  24.1 fps"), redrawn at most 5 times a second by its own
// thread so that the executor's threads never wait on the terminal. Only used on a terminal.
class ProgressLine {
 public:
  ProgressLine() : start_(Clock::now()), thread_([this] { loop(); }) {}
  ~ProgressLine() { finish(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  // Called by the executor from any thread.
  void frame_done(std::uint64_t frames_done) {
    std::uint64_t seen = frames_.load(std::memory_order_relaxed);
    while (frames_done > seen && !frames_.compare_exchange_weak(seen, frames_done)) {
    }
  }

  void finish() {
    {
      std::lock_guard lock(mutex_);
      if (done_) return;
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
    if (drawn_) std::fputs("\r\033[K", stderr);  // erase the line; the summary follows on stdout
    std::fflush(stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;

  void loop() {
    std::uint64_t drawn_frames = 0;
    std::unique_lock lock(mutex_);
    while (!wake_.wait_for(lock, std::chrono::milliseconds(200), [this] { return done_; })) {
      const std::uint64_t frames = frames_.load();
      if (frames == drawn_frames) continue;
      drawn_frames = frames;
      const double seconds = std::chrono::duration<double>(Clock::now() - start_).count();
      std::fprintf(stderr, "\r\033[Kframes %llu  %.1f fps", static_cast<unsigned long long>(frames),
                   seconds > 0 ? static_cast<double>(frames) / seconds : 0.0);
      std::fflush(stderr);
      drawn_ = true;
    }
  }

  const Clock::time_point start_;
  std::atomic<std::uint64_t> frames_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_ = false;
  bool drawn_ = false;  // written by the thread, read after join
  std::thread thread_;  // last: starts once everything above is initialised
};

}  // namespace

int cmd_run(const GlobalOptions& global, const RunCommand& cmd) {
  const auto registry = load_registry(global);
  const core::ValidationResult validation =
      validate_file(*registry, global.variables, cmd.pipeline, cmd.overrides, cmd.output_dir, cmd.check_input_files);
  std::cerr << core::format_diagnostics(validation.diagnostics);
  if (!validation.ok()) {
    std::cerr << format_variables(validation.variables);
    std::cerr << cmd.pipeline.string() << ": invalid pipeline, nothing was run\n";
    return kExitFailure;
  }
  if ((cmd.realtime || cmd.live) && !validation.pipeline.timed) {
    std::cerr << "visionpipe: error: " << (cmd.live ? "--live" : "--realtime")
              << " paces timed sources, and no source of " << cmd.pipeline.string()
              << " is timed (its sources run frame by frame); nothing was run\n";
    return kExitFailure;
  }

  std::error_code ec;
  fs::create_directories(cmd.output_dir, ec);
  if (ec) {
    std::cerr << "visionpipe: error: cannot create output folder '" << cmd.output_dir.string()
              << "': " << ec.message() << "\n";
    return kExitFailure;
  }

  core::RunOptions options;
  options.max_frames = cmd.frames;
  options.threads = cmd.threads;
  options.max_frames_in_flight = cmd.max_in_flight;
  options.realtime = cmd.realtime;
  options.live = cmd.live;
  options.live_buffer = cmd.live_buffer;
  options.output_dir = fs::absolute(cmd.output_dir);
  options.trace_file = cmd.trace_file;

  core::RunResult result;
  {
    StopOnSignal stop_on_signal;
    options.stop = stop_on_signal.flag();
    std::unique_ptr<ProgressLine> progress;
    if (::isatty(STDERR_FILENO)) {
      progress = std::make_unique<ProgressLine>();
      options.on_frame_done = [p = progress.get()](std::uint64_t frames) { p->frame_done(frames); };
    }
    result = core::run_pipeline(validation.pipeline, *registry, options);
    if (progress) progress->finish();
  }

  // Reports are written whatever happened, so that what ran before a failure is on record.
  std::cout << core::format_timing_table(result);  // ends with "N frames in T ms (F frames/s)"
  if (!result.initial_profile.empty()) {
    // "profiles: started in 'land'; 1 switch: frame 61 land -> underwater (reading 1.0213)"
    std::cout << "profiles: started in '" << result.initial_profile << "'; " << result.profile_switches.size()
              << (result.profile_switches.size() == 1 ? " switch" : " switches");
    for (size_t k = 0; k < result.profile_switches.size(); ++k) {
      const core::ProfileSwitch& s = result.profile_switches[k];
      std::cout << (k ? ", " : ": ") << "frame " << s.frame << " " << s.from << " -> " << s.to << " (reading "
                << s.reading << ")";
    }
    std::cout << "\n";
  }
  std::cout.flush();
  int status = kExitOk;
  try {
    core::write_run_reports(result, cmd.output_dir);
    if (global.verbose)
      std::cerr << "wrote " << (cmd.output_dir / "metrics.json").string() << " and "
                << (cmd.output_dir / "timing.json").string() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "visionpipe: error: " << e.what() << "\n";
    status = kExitFailure;
  }
  for (const std::string& warning : core::metrics_without_value(result))
    std::cerr << "visionpipe: warning: " << warning << "\n";
  for (const std::string& warning : result.stream_warnings) std::cerr << "visionpipe: warning: " << warning << "\n";

  // An interrupt is recorded as a failure of phase "interrupt" (with interrupted set); anything
  // else in `failure` is a real one.
  for (const core::RunFailure& later : result.later_failures)
    std::cerr << "visionpipe: error (after the first failure): " << later.str() << "\n";
  if (result.interrupted) {
    if (result.failure)
      std::cerr << "visionpipe: " << result.failure->str() << "\n";
    else
      std::cerr << "visionpipe: interrupted after " << result.frames << " frames\n";
    return kExitInterrupted;
  }
  if (result.failure) {
    std::cerr << "visionpipe: error: " << result.failure->str() << "\n";
    if (global.verbose && !result.failure->detail.empty())
      std::cerr << "  detail: " << result.failure->detail << "\n";
    return kExitFailure;
  }
  if (!result.ok) {
    std::cerr << "visionpipe: error: the run did not complete\n";
    return kExitFailure;
  }
  return status;
}

}  // namespace visionpipe::cli
