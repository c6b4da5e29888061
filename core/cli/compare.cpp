// `visionpipe compare A.yaml B.yaml ... --report DIR`: run several pipelines on the same input, one
// after another (each in a process of its own, see below), and write a comparison: DIR/summary.csv, DIR/summary.json,
// DIR/index.html, and each run's own folder DIR/runs/<name>/ (metrics.json, timing.json,
// trace.json and whatever its stages wrote).
//
// Same input: the source nodes (nodes without inputs) of every valid pipeline must have the same
// stages and parameters after the --set overrides (node ids may differ); otherwise nothing runs and
// the command exits 1, unless --allow-different-inputs is given, in which case the difference is a
// warning on stderr and in the report. An invalid pipeline, or one whose run fails, is reported as
// such, the others still run and are reported, and the exit status is 1.
//
// Each run happens in a child process (fork), so that a plugin that crashes (a segfault, an abort)
// takes only its own run down: that pipeline is reported as failed with the signal's name, the
// others still run, and the report is written. The child sends its result back in a file.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <thread>

#include "cli.hpp"
#include "compare.hpp"
#include "visionpipe/core/pipeline.hpp"
#include "visionpipe/io.hpp"

namespace visionpipe::cli {

namespace fs = std::filesystem;
using compare::ComparedRun;
using compare::CompareReport;
using compare::RunStatus;

namespace {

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

// "id: stage {params}" of one source node, output paths left out (each run has its own folder).
std::string source_signature(const core::ResolvedNode& node, bool with_id) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [key, value] : node.params.all()) {
    const auto& specs = node.stage->info.contract.params;
    // An init-capture: clang 14 (the sanitizer build's compiler) cannot capture a structured binding.
    const auto spec =
        std::find_if(specs.begin(), specs.end(), [&key = key](const ParamSpec& s) { return s.name == key; });
    if (spec != specs.end() && spec->type == ParamType::kOutputPath) continue;
    params[key] = param_value_to_json(value);
  }
  return (with_id ? node.id + ": " : "") + node.stage->info.name + " " + params.dump();
}

std::vector<std::string> source_signatures(const core::ValidatedPipeline& pipeline, bool with_id) {
  std::vector<std::string> out;
  for (const core::ResolvedNode& node : pipeline.nodes)
    if (node.inputs.empty()) out.push_back(source_signature(node, with_id));
  std::sort(out.begin(), out.end());
  return out;
}

compare::InputCheck check_inputs(const std::vector<ComparedRun>& runs,
                                 const std::vector<core::ValidationResult>& validations) {
  compare::InputCheck check;
  const ComparedRun* reference = nullptr;
  std::vector<std::string> reference_sources;
  std::ostringstream differences;
  std::size_t valid = 0;
  for (size_t k = 0; k < runs.size(); ++k) {
    if (!validations[k].ok()) continue;
    ++valid;
    const std::vector<std::string> sources = source_signatures(validations[k].pipeline, false);
    if (!reference) {
      reference = &runs[k];
      reference_sources = sources;
      check.sources = source_signatures(validations[k].pipeline, true);
      continue;
    }
    if (sources == reference_sources) continue;
    check.same = false;
    std::vector<std::string> only_here, only_there;
    std::set_difference(sources.begin(), sources.end(), reference_sources.begin(), reference_sources.end(),
                        std::back_inserter(only_here));
    std::set_difference(reference_sources.begin(), reference_sources.end(), sources.begin(), sources.end(),
                        std::back_inserter(only_there));
    differences << " Pipeline '" << runs[k].name << "' (" << runs[k].file.string() << ")";
    for (const std::string& s : only_here) differences << " has source " << s << ",";
    for (const std::string& s : only_there) differences << " lacks source " << s << ",";
    differences << " compared with '" << reference->name << "'.";
  }
  if (valid == 0) {
    check.message = "No pipeline is valid: no input to compare.";
  } else if (check.same) {
    std::ostringstream os;
    os << "Same input: the " << valid << " valid pipeline" << (valid == 1 ? "" : "s") << " have the same "
       << reference_sources.size() << " source node" << (reference_sources.size() == 1 ? "" : "s")
       << " (stage and parameters after the overrides; output paths not compared).";
    check.message = os.str();
  } else {
    check.message = "The pipelines read different inputs:" + differences.str();
  }
  return check;
}

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

// Runs one valid pipeline into run.run_dir and records how it went in `run`.
void run_one(const GlobalOptions& global, const CompareCommand& cmd, const core::Registry& registry,
             const core::ValidatedPipeline& pipeline, const std::atomic<bool>* stop, ComparedRun& run) {
  core::RunOptions options;
  options.stop = stop;
  options.max_frames = cmd.frames;
  options.threads = cmd.threads;
  options.max_frames_in_flight = cmd.max_in_flight;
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

// run_one() in a child process. The parent stays single-threaded (it loads plugins and validates,
// but never runs a pipeline itself), so fork() without exec is safe, and the child inherits the
// registry and the validated pipeline as they are. The child has a process group of its own, so a
// Ctrl-C on the terminal reaches the parent only, which passes it on once (a second one would kill
// the child before it writes its reports); and it dies with the parent, should the parent be killed.
void run_in_child(const GlobalOptions& global, const CompareCommand& cmd, const core::Registry& registry,
                  const core::ValidatedPipeline& pipeline, const StopOnSignal& stop_on_signal,
                  const fs::path& result_file, ComparedRun& run) {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const pid_t parent = ::getpid();
  // A Ctrl-C that came before the fork is in the child's copy of the flag already, and the handler
  // that caught it has put the default action back, which the child inherits: passing the signal
  // on would kill the child instead of stopping its run.
  const bool stop_before_fork = stop_on_signal.requested();
  const pid_t pid = ::fork();
  if (pid < 0) {
    run.status = RunStatus::kFailed;
    run.error = std::string("cannot start a process for the run: ") + std::strerror(errno);
    return;
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(1);
    int code = 0;
    try {
      run_one(global, cmd, registry, pipeline, stop_on_signal.flag(), run);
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

  int wait_status = 0;
  bool passed_on = stop_before_fork;
  for (;;) {
    const pid_t done = ::waitpid(pid, &wait_status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) {
      run.status = RunStatus::kFailed;
      run.error = std::string("lost the run's process: ") + std::strerror(errno);
      return;
    }
    if (stop_on_signal.requested() && !passed_on) {
      ::kill(pid, SIGINT);
      passed_on = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  std::error_code ec;
  if (WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0) {
    try {
      std::ifstream in(result_file, std::ios::binary);
      run_outcome_from_json(nlohmann::json::parse(in), run);
      fs::remove(result_file, ec);
      return;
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
  fs::remove(result_file, ec);
}

}  // namespace

int cmd_compare(const GlobalOptions& global, const CompareCommand& cmd) {
  // The charts need gnuplot: find out before spending time on the runs.
  const std::optional<fs::path> gnuplot = compare::find_gnuplot();
  if (!gnuplot) {
    std::cerr << "visionpipe: error: gnuplot not found on PATH; the report's charts are drawn with it "
                 "(Debian: apt-get install gnuplot-nox). Nothing was run.\n";
    return kExitFailure;
  }

  const auto registry = load_registry(global);
  CompareReport report;
  report.created_utc = utc_now();
  report.frames_limit = cmd.frames;
  report.overrides = cmd.overrides;
  const fs::path runs_root = cmd.report_dir / "runs";

  std::set<std::string> taken;
  std::vector<core::ValidationResult> validations;
  for (const fs::path& file : cmd.pipelines) {
    ComparedRun run;
    run.file = file;
    run.name = unique_run_name(file, taken);
    run.run_dir = runs_root / run.name;
    // Relative output paths of each pipeline resolve against its own run folder.
    validations.push_back(validate_file(*registry, file, cmd.overrides, run.run_dir, cmd.check_input_files));
    const core::ValidationResult& validation = validations.back();
    if (validation.ok()) {
      run.description = validation.pipeline.description;
      for (const core::ResolvedNode& node : validation.pipeline.nodes)
        run.declared_metrics[node.id] = node.stage->info.contract.metrics;
      std::cerr << core::format_diagnostics(validation.diagnostics);  // warnings
    } else {
      run.status = RunStatus::kInvalid;
      run.error = core::format_diagnostics(validation.diagnostics);
      std::cerr << run.error << file.string() << ": invalid pipeline, not run\n";
    }
    report.runs.push_back(std::move(run));
  }

  report.inputs = check_inputs(report.runs, validations);
  if (!report.inputs.same) {
    if (!cmd.allow_different_inputs) {
      std::cerr << "visionpipe: error: " << report.inputs.message
                << "\nNothing was run; pass --allow-different-inputs to compare them anyway.\n";
      return kExitFailure;
    }
    std::cerr << "visionpipe: warning: " << report.inputs.message << "\n";
  }

  std::error_code ec;
  fs::create_directories(runs_root, ec);
  if (ec) {
    std::cerr << "visionpipe: error: cannot create report folder '" << runs_root.string() << "': " << ec.message()
              << "\n";
    return kExitFailure;
  }
  // Ctrl-C stops the run in progress after its frames in flight, skips the remaining ones and
  // still writes the report of what ran; the exit status is then 130, as for `run`.
  StopOnSignal stop_on_signal;
  for (size_t k = 0; k < report.runs.size(); ++k) {
    ComparedRun& run = report.runs[k];
    if (stop_on_signal.requested()) {
      if (validations[k].ok()) {
        run.status = RunStatus::kNotRun;
        run.error = "not run: the comparison was interrupted";
      }
      continue;
    }
    // The folder is compare's own: what an earlier comparison left there must not show up again.
    fs::remove_all(run.run_dir, ec);
    if (ec) {
      run.status = RunStatus::kFailed;
      run.error = "cannot clear '" + run.run_dir.string() + "': " + ec.message();
      continue;
    }
    if (!validations[k].ok()) continue;
    fs::create_directories(run.run_dir, ec);
    if (ec) {
      run.status = RunStatus::kFailed;
      run.error = "cannot create '" + run.run_dir.string() + "': " + ec.message();
      continue;
    }
    std::cerr << "compare: running " << run.name << " (" << k + 1 << "/" << report.runs.size() << ")\n";
    run_in_child(global, cmd, *registry, validations[k].pipeline, stop_on_signal,
                 cmd.report_dir / (".run-" + std::to_string(::getpid()) + "-" + std::to_string(k) + ".json"), run);
    if (run.status != RunStatus::kOk)
      std::cerr << "visionpipe: error: pipeline '" << run.name << "' " << compare::to_string(run.status)
                << ": " << run.error << "\n";
  }

  int status = kExitOk;
  for (const ComparedRun& run : report.runs)
    if (run.status != RunStatus::kOk) status = kExitFailure;
  if (stop_on_signal.requested()) status = kExitInterrupted;

  compare::print_summary(report, std::cout);
  std::cout.flush();

  try {
    write_file_atomically(cmd.report_dir / "summary.csv", compare::summary_csv(report));
    write_file_atomically(cmd.report_dir / "summary.json", compare::summary_json(report).dump(2) + "\n");
  } catch (const std::exception& e) {
    std::cerr << "visionpipe: error: " << e.what() << "\n";
    return kExitFailure;
  }
  compare::HtmlOptions html;
  html.gnuplot = *gnuplot;
  html.scratch_dir = cmd.report_dir / (".charts-" + std::to_string(::getpid()));
  html.images_per_folder = cmd.images_per_folder;
  try {
    const std::string page = compare::build_html_report(report, html);
    write_file_atomically(cmd.report_dir / "index.html", page);
    std::cerr << "compare: report in " << (cmd.report_dir / "index.html").string() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "visionpipe: error: index.html not written: " << e.what() << "\n";
    fs::remove(cmd.report_dir / "index.html", ec);  // an earlier comparison's page would mislead
    status = kExitFailure;
  }
  fs::remove_all(html.scratch_dir, ec);
  return status;
}

}  // namespace visionpipe::cli
