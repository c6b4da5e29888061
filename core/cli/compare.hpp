// `visionpipe compare`: what the command measured about each pipeline, and the files made from it
// (summary.csv, summary.json, the terminal tables in compare_summary.cpp; index.html in
// report_html.cpp, its charts drawn by gnuplot in report_charts.cpp).
//
// The core knows nothing of any algorithm, and neither does this: a run is described by its
// RunResult (per-stage timing, every node's final metrics), the metrics its stages' contracts
// declare (unit, which way is better, per-frame patterns), its trace (per-frame times) and the
// files it wrote into its own folder (images shown side by side).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "visionpipe/core/executor.hpp"
#include "visionpipe/core/metrics.hpp"

namespace visionpipe::cli::compare {

// Median and 95th percentile (nearest rank, exact: one sample per frame) of per-frame times.
struct Quantiles {
  std::size_t samples = 0;
  double median_ms = 0;
  double p95_ms = 0;
};
Quantiles quantiles_of(std::vector<double> samples_ms);

// Per-frame times read back from a run's Chrome trace (one event per process() call): the compute
// time of a frame is the sum of its stages' process() durations, its latency the time from the
// first call's start to the last call's end (stages of consecutive frames overlap, so latency is not
// 1 / throughput). Frames with index >= `frames` (the call in which a source ended its stream,
// frames dropped by a failure) are left out.
struct FrameTimes {
  Quantiles compute;
  Quantiles latency;
};
FrameTimes frame_times_from_trace(const std::filesystem::path& trace_file, std::uint64_t frames);

enum class RunStatus {
  kOk,           // validated and ran to the end
  kInvalid,      // failed validation: not run
  kFailed,       // a stage failed (or the reports could not be written)
  kInterrupted,  // Ctrl-C / SIGTERM
  kNotRun,       // valid, but not run (the inputs differ and the comparison was refused)
};
const char* to_string(RunStatus status);

// Numbers in the report's tables (terminal and page): `digits` decimals; metric values with enough
// digits for percentages and millimetres and no exponent for counts. Non-finite values as
// format_number writes them.
std::string fixed_text(double v, int digits = 3);
std::string metric_text(double v);

struct ComparedRun {
  std::string name;                // unique among the runs, safe as a folder name
  std::filesystem::path file;      // the pipeline YAML as given
  std::string description;
  RunStatus status = RunStatus::kNotRun;
  std::string error;               // why it is not kOk (diagnostics or the run's failure), one text
  std::filesystem::path run_dir;   // <report>/runs/<name>: the run's --output folder
  core::RunResult result;          // default (empty) when not run
  // Node id -> the metrics its stage's contract declares (for every node of a valid pipeline).
  std::map<std::string, std::vector<MetricSpec>> declared_metrics;
  FrameTimes frame_times;
  bool ran() const { return status == RunStatus::kOk || status == RunStatus::kFailed ||
                            status == RunStatus::kInterrupted; }
};

// Whether every valid pipeline reads the same input: the same source nodes (nodes without inputs),
// compared by stage and parameters after the --set overrides (paths absolute; output paths left
// out, since each run writes into its own folder); node ids may differ.
struct InputCheck {
  bool same = true;
  std::vector<std::string> sources;  // the first valid pipeline's sources, "id: stage {params}"
  std::string message;               // for people: what was compared, or what differs
};

struct CompareReport {
  std::vector<ComparedRun> runs;  // in command-line order
  InputCheck inputs;
  std::optional<std::uint64_t> frames_limit;
  std::vector<std::string> overrides;
  std::string created_utc;  // "2026-12-12 23:01:02 UTC"
};

// --- the table (compare_summary.cpp) -----------------------------------------------------------

// Every metric of a run, flattened: "node.metric" -> value.
std::map<std::string, double> flat_metrics(const ComparedRun& run);
// The declaration a flattened metric ("node.metric") of `run` matches, or nullopt.
std::optional<core::MetricMatch> declared_metric(const ComparedRun& run, const std::string& flat_name);
// The same, in the first run of the report that declares it (columns are the union over the runs).
std::optional<core::MetricMatch> declared_metric(const CompareReport& report, const std::string& flat_name);
// Whether a metric is one of a per-frame series: its declaration is a pattern with a {frame}
// placeholder. Plotted, kept in the files, left out of the printed tables.
bool is_per_frame_metric(const core::MetricMatch& match);
// "lower is better", "higher is better", or "" for MetricGoal::kNone.
std::string goal_text(MetricGoal goal);

// One row per pipeline: name, file, status, frames, wall_ms, frames_per_second, frame compute and
// latency median/p95, then <node>.p50_ms / <node>.p95_ms per stage and <node>.<metric> per metric
// (the union over the runs, empty where a run has none).
std::string summary_csv(const CompareReport& report);
nlohmann::json summary_json(const CompareReport& report);
// The terminal tables: per pipeline, per stage, and the metrics (one column per pipeline).
void print_summary(const CompareReport& report, std::ostream& out);

// --- the HTML page (report_html.cpp, report_charts.cpp) ----------------------------------------

struct HtmlOptions {
  std::filesystem::path gnuplot;      // the gnuplot executable
  std::filesystem::path scratch_dir;  // for gnuplot's script and SVGs; created and removed
  std::size_t images_per_folder = 4;  // image rows shown per folder of the runs' outputs
};

// The chart SVGs, each with a title, in page order. Throws visionpipe::Error when gnuplot fails.
struct Chart {
  std::string title;
  std::string svg;
};
std::vector<Chart> render_charts(const CompareReport& report, const HtmlOptions& options);

// The whole self-contained page (images and charts as data: URIs). Throws when a chart fails.
std::string build_html_report(const CompareReport& report, const HtmlOptions& options);

// What the pages of `compare` and `sweep` share: HTML text escaping, base64 (for data: URIs), the
// style sheet.
std::string html_escape(const std::string& s);
std::string base64(const std::string& bytes);
extern const char* const kReportStyle;

// The gnuplot executable found on PATH, or nullopt.
std::optional<std::filesystem::path> find_gnuplot();

}  // namespace visionpipe::cli::compare
