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
// others still run, and the report is written (child_run.hpp).
#include <unistd.h>

#include <algorithm>
#include <iostream>
#include <set>
#include <sstream>

#include "child_run.hpp"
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
  report.created_utc = compare::utc_now();
  const compare::RunLimits limits{cmd.frames, cmd.threads, cmd.max_in_flight};
  report.frames_limit = cmd.frames;
  report.overrides = cmd.overrides;
  const fs::path runs_root = cmd.report_dir / "runs";

  std::set<std::string> taken;
  std::vector<core::ValidationResult> validations;
  for (const fs::path& file : cmd.pipelines) {
    ComparedRun run;
    run.file = file;
    run.name = compare::unique_run_name(file, taken);
    run.run_dir = runs_root / run.name;
    // Relative output paths of each pipeline resolve against its own run folder.
    validations.push_back(validate_file(*registry, global.variables, file, cmd.overrides, run.run_dir, cmd.check_input_files));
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
    compare::run_in_child(global, limits, *registry, validations[k].pipeline, stop_on_signal,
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
