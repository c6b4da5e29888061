// Running a pipeline in a child process: see child_run.hpp.
#include "child_run.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <thread>

#include "visionpipe/core/executor.hpp"
#include "visionpipe/core/metrics.hpp"
#include "visionpipe/core/pipeline.hpp"
#include "visionpipe/io.hpp"

namespace visionpipe::cli::compare {

namespace fs = std::filesystem;

// A folder name from the pipeline's name: letters, digits, '.', '_' and '-' kept, the rest '_'.
std::string folder_name(const std::string& name) {
  std::string out;
  for (char c : name) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '-';
    out += keep ? c : '_';
  }
  if (out.empty() || out == "." || out == "..") out = "pipeline";
  return out;
}

// The pipeline's `name`, else its file's stem; made unique with -2, -3, ...
std::string unique_run_name(const fs::path& file, std::set<std::string>& taken) {
  const core::ParseResult parsed = core::load_pipeline(file);
  std::string base = folder_name(parsed.doc.name.empty() ? file.stem().string() : parsed.doc.name);
  std::string name = base;
  for (int k = 2; !taken.insert(name).second; ++k) name = base + "-" + std::to_string(k);
  return name;
}

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

namespace {

// Runs one valid pipeline into run.run_dir and records how it went in `run`.
void run_one(const GlobalOptions& global, const RunLimits& limits, const core::Registry& registry,
             const core::ValidatedPipeline& pipeline, const std::atomic<bool>* stop, ComparedRun& run) {
  core::RunOptions options;
  options.stop = stop;
  options.max_frames = limits.frames;
  options.threads = limits.threads;
  options.max_frames_in_flight = limits.max_in_flight;
  options.output_dir = fs::absolute(run.run_dir);
  options.trace_file = options.output_dir / "trace.json";
  run.result = core::run_pipeline(pipeline, registry, options);

  std::vector<std::string> errors;
  if (run.result.failure) errors.push_back(run.result.failure->str());
  for (const core::RunFailure& later : run.result.later_failures) errors.push_back(later.str());
  if (global.verbose && run.result.failure && !run.result.failure->detail.empty())
    errors.push_back("detail: " + run.result.failure->detail);
  try {
    core::write_run_reports(run.result, run.run_dir);
  } catch (const std::exception& e) {
    errors.push_back(e.what());
  }
  try {
    run.frame_times = compare::frame_times_from_trace(*options.trace_file, run.result.frames);
  } catch (const std::exception& e) {
    errors.push_back(std::string("per-frame times unavailable: ") + e.what());
  }
  if (!run.result.ok && !run.result.failure) errors.push_back("the run did not complete");

  if (run.result.interrupted) run.status = RunStatus::kInterrupted;
  else if (!errors.empty()) run.status = RunStatus::kFailed;
  else run.status = RunStatus::kOk;
  std::ostringstream os;
  for (size_t i = 0; i < errors.size(); ++i) os << (i ? "\n" : "") << errors[i];
  run.error = os.str();
}

// --- a run in a child process ------------------------------------------------------------------
// What run_one() measured travels from the child to the parent as JSON. Metric values may be NaN or
// infinite (an evaluator with nothing to score), which JSON numbers cannot hold: those are strings.

nlohmann::json number_to_json(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
}

double number_from_json(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string text = j.get<std::string>();
  if (text == "nan") return std::nan("");
  return text == "inf" ? HUGE_VAL : -HUGE_VAL;
}

nlohmann::json failure_to_json(const core::RunFailure& f) {
  return {{"node_id", f.node_id},
          {"stage", f.stage},
          {"plugin", f.plugin},
          {"frame_index", f.frame_index ? nlohmann::json(*f.frame_index) : nlohmann::json(nullptr)},
          {"phase", f.phase},
          {"message", f.message},
          {"detail", f.detail}};
}

core::RunFailure failure_from_json(const nlohmann::json& j) {
  core::RunFailure f;
  f.node_id = j.at("node_id").get<std::string>();
  f.stage = j.at("stage").get<std::string>();
  f.plugin = j.at("plugin").get<std::string>();
  if (!j.at("frame_index").is_null()) f.frame_index = j.at("frame_index").get<std::uint64_t>();
  f.phase = j.at("phase").get<std::string>();
  f.message = j.at("message").get<std::string>();
  f.detail = j.at("detail").get<std::string>();
  return f;
}

nlohmann::json quantiles_to_json(const compare::Quantiles& q) {
  return {{"samples", q.samples}, {"median_ms", number_to_json(q.median_ms)}, {"p95_ms", number_to_json(q.p95_ms)}};
}

compare::Quantiles quantiles_from_json(const nlohmann::json& j) {
  return {j.at("samples").get<std::size_t>(), number_from_json(j.at("median_ms")), number_from_json(j.at("p95_ms"))};
}

nlohmann::json run_outcome_to_json(const ComparedRun& run) {
  const core::RunResult& r = run.result;
  nlohmann::json later = nlohmann::json::array();
  for (const core::RunFailure& f : r.later_failures) later.push_back(failure_to_json(f));
  nlohmann::json timing = nlohmann::json::array();
  for (const core::StageTiming& t : r.timing)
    timing.push_back({{"node_id", t.node_id}, {"stage", t.stage}, {"frames", t.frames},
                      {"mean_ms", number_to_json(t.mean_ms)}, {"p50_ms", number_to_json(t.p50_ms)},
                      {"p95_ms", number_to_json(t.p95_ms)}, {"max_ms", number_to_json(t.max_ms)},
                      {"total_ms", number_to_json(t.total_ms)}});
  nlohmann::json metrics = nlohmann::json::object();
  for (const auto& [node, values] : r.metrics) {
    nlohmann::json per_node = nlohmann::json::object();
    for (const auto& [name, value] : values) per_node[name] = number_to_json(value);
    metrics[node] = std::move(per_node);
  }
  return {{"status", static_cast<int>(run.status)},
          {"error", run.error},
          {"ok", r.ok},
          {"interrupted", r.interrupted},
          {"failure", r.failure ? failure_to_json(*r.failure) : nlohmann::json(nullptr)},
          {"later_failures", std::move(later)},
          {"frames", r.frames},
          {"wall_ms", number_to_json(r.wall_ms)},
          {"timing", std::move(timing)},
          {"metrics", std::move(metrics)},
          {"compute", quantiles_to_json(run.frame_times.compute)},
          {"latency", quantiles_to_json(run.frame_times.latency)}};
}

void run_outcome_from_json(const nlohmann::json& j, ComparedRun& run) {
  core::RunResult& r = run.result;
  run.status = static_cast<RunStatus>(j.at("status").get<int>());
  run.error = j.at("error").get<std::string>();
  r.ok = j.at("ok").get<bool>();
  r.interrupted = j.at("interrupted").get<bool>();
  if (!j.at("failure").is_null()) r.failure = failure_from_json(j.at("failure"));
  for (const auto& f : j.at("later_failures")) r.later_failures.push_back(failure_from_json(f));
  r.frames = j.at("frames").get<std::uint64_t>();
  r.wall_ms = number_from_json(j.at("wall_ms"));
  for (const auto& t : j.at("timing"))
    r.timing.push_back({t.at("node_id").get<std::string>(), t.at("stage").get<std::string>(),
                        t.at("frames").get<std::uint64_t>(), number_from_json(t.at("mean_ms")),
                        number_from_json(t.at("p50_ms")), number_from_json(t.at("p95_ms")),
                        number_from_json(t.at("max_ms")), number_from_json(t.at("total_ms"))});
  for (const auto& [node, values] : j.at("metrics").items())
    for (const auto& [name, value] : values.items()) r.metrics[node][name] = number_from_json(value);
  run.frame_times.compute = quantiles_from_json(j.at("compute"));
  run.frame_times.latency = quantiles_from_json(j.at("latency"));
}

}  // namespace

std::optional<ChildRun> start_child_run(const GlobalOptions& global, const RunLimits& limits,
                                        const core::Registry& registry, const core::ValidatedPipeline& pipeline,
                                        const StopOnSignal& stop_on_signal, const fs::path& result_file,
                                        ComparedRun& run, const fs::path& log_file) {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const pid_t parent = ::getpid();
  // A Ctrl-C that came before the fork is in the child's copy of the flag already: no need to pass
  // it on. SIGINT and SIGTERM are blocked from this check until each side is ready: one that comes
  // meanwhile waits, pending in the parent, whose handler then runs after the fork and passes it on;
  // the child unblocks only after rearm_in_child() has put its handler back, so a signal passed on
  // stops its run instead of killing it (the default action the parent's handler leaves behind,
  // which a child that had not rearmed yet would meet: seen under ASan, whose fork is slow).
  sigset_t stop_signals, previous_mask;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  ::pthread_sigmask(SIG_BLOCK, &stop_signals, &previous_mask);
  const bool stop_before_fork = stop_on_signal.requested();
  const pid_t pid = ::fork();
  if (pid != 0) ::pthread_sigmask(SIG_SETMASK, &previous_mask, nullptr);  // the parent, forked or not
  if (pid < 0) {
    run.status = RunStatus::kFailed;
    run.error = std::string("cannot start a process for the run: ") + std::strerror(errno);
    return std::nullopt;
  }
  if (pid == 0) {
    stop_on_signal.rearm_in_child();
    ::pthread_sigmask(SIG_SETMASK, &previous_mask, nullptr);
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(1);
    if (!log_file.empty()) {
      const int fd = ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd < 0 || ::dup2(fd, STDOUT_FILENO) < 0 || ::dup2(fd, STDERR_FILENO) < 0) ::_exit(1);
      ::close(fd);
    }
    int code = 0;
    try {
      run_one(global, limits, registry, pipeline, stop_on_signal.flag(), run);
      write_file_atomically(result_file, run_outcome_to_json(run).dump() + "\n");
    } catch (const std::exception& e) {
      std::cerr << "visionpipe: error: pipeline '" << run.name << "': " << e.what() << "\n";
      code = 1;
    }
    std::cout.flush();
    std::cerr.flush();
    // No exit handlers or destructors: they belong to the parent's copy of this process.
    ::_exit(code);
  }
  return ChildRun{pid, result_file, stop_before_fork};
}

void interrupt_child_run(ChildRun& child) {
  if (child.interrupted) return;
  ::kill(child.pid, SIGINT);
  child.interrupted = true;
}

bool poll_child_run(ChildRun& child, ComparedRun& run) {
  int wait_status = 0;
  const pid_t done = ::waitpid(child.pid, &wait_status, WNOHANG);
  if (done == 0 || (done < 0 && errno == EINTR)) return false;
  std::error_code ec;
  if (done < 0) {
    run.status = RunStatus::kFailed;
    run.error = std::string("lost the run's process: ") + std::strerror(errno);
    fs::remove(child.result_file, ec);
    return true;
  }
  if (WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0) {
    try {
      std::ifstream in(child.result_file, std::ios::binary);
      run_outcome_from_json(nlohmann::json::parse(in), run);
      fs::remove(child.result_file, ec);
      return true;
    } catch (const std::exception& e) {
      run.status = RunStatus::kFailed;
      run.error = std::string("the run's result could not be read back: ") + e.what();
    }
  } else if (WIFSIGNALED(wait_status)) {
    run.status = RunStatus::kFailed;
    run.error = "the pipeline's process was killed by " + core::describe_signal(WTERMSIG(wait_status)) +
                " (a crash in a stage or plugin); its metrics and timing are lost, what it wrote is in '" +
                run.run_dir.string() + "'";
  } else {
    run.status = RunStatus::kFailed;
    run.error = "the pipeline's process ended with exit status " + std::to_string(WEXITSTATUS(wait_status)) +
                " without a result";
  }
  fs::remove(child.result_file, ec);
  return true;
}

void run_in_child(const GlobalOptions& global, const RunLimits& limits, const core::Registry& registry,
                  const core::ValidatedPipeline& pipeline, const StopOnSignal& stop_on_signal,
                  const fs::path& result_file, ComparedRun& run) {
  std::optional<ChildRun> child =
      start_child_run(global, limits, registry, pipeline, stop_on_signal, result_file, run);
  if (!child) return;
  while (!poll_child_run(*child, run)) {
    if (stop_on_signal.requested()) interrupt_child_run(*child);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace visionpipe::cli::compare
