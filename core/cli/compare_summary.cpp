// `visionpipe compare`: per-frame times from the trace, and the summary table as CSV, JSON and text.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include "cli.hpp"
#include "compare.hpp"
#include "visionpipe/error.hpp"
#include "visionpipe/io.hpp"

namespace visionpipe::cli::compare {

namespace fs = std::filesystem;
using nlohmann::json;

Quantiles quantiles_of(std::vector<double> samples_ms) {
  Quantiles q;
  q.samples = samples_ms.size();
  if (samples_ms.empty()) return q;
  std::sort(samples_ms.begin(), samples_ms.end());
  // Nearest rank: the smallest sample with at least p * n samples at or below it.
  const auto rank = [&](double p) {
    const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(samples_ms.size())));
    return samples_ms[std::clamp<std::size_t>(k, 1, samples_ms.size()) - 1];
  };
  q.median_ms = rank(0.5);
  q.p95_ms = rank(0.95);
  return q;
}

FrameTimes frame_times_from_trace(const fs::path& trace_file, std::uint64_t frames) {
  std::ifstream in(trace_file, std::ios::binary);
  if (!in) VP_THROW("cannot read trace file '" << trace_file.string() << "'");
  json trace;
  try {
    trace = json::parse(in);
  } catch (const json::exception& e) {
    VP_THROW("trace file '" << trace_file.string() << "' is not JSON: " << e.what());
  }
  struct Frame {
    double compute_us = 0;
    double first_start_us = INFINITY;
    double last_end_us = -INFINITY;
  };
  std::map<std::uint64_t, Frame> by_frame;
  for (const json& event : trace.value("traceEvents", json::array())) {
    // process() calls: complete events ("X") with a frame and no phase (open/close carry a phase).
    if (event.value("ph", "") != "X") continue;
    const json& args = event.contains("args") ? event["args"] : json::object();
    if (!args.contains("frame") || args.contains("phase")) continue;
    const auto frame = args["frame"].get<std::uint64_t>();
    if (frame >= frames) continue;
    const double ts = event.value("ts", 0.0), dur = event.value("dur", 0.0);
    Frame& f = by_frame[frame];
    f.compute_us += dur;
    f.first_start_us = std::min(f.first_start_us, ts);
    f.last_end_us = std::max(f.last_end_us, ts + dur);
  }
  std::vector<double> compute_ms, latency_ms;
  for (const auto& [index, f] : by_frame) {
    compute_ms.push_back(f.compute_us * 1e-3);
    latency_ms.push_back((f.last_end_us - f.first_start_us) * 1e-3);
  }
  return {quantiles_of(std::move(compute_ms)), quantiles_of(std::move(latency_ms))};
}

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kOk: return "ok";
    case RunStatus::kInvalid: return "invalid";
    case RunStatus::kFailed: return "failed";
    case RunStatus::kInterrupted: return "interrupted";
    case RunStatus::kNotRun: return "not_run";
  }
  return "?";
}

std::map<std::string, double> flat_metrics(const ComparedRun& run) {
  std::map<std::string, double> flat;
  for (const auto& [node, metrics] : run.result.metrics)
    for (const auto& [name, value] : metrics) flat[node + "." + name] = value;
  return flat;
}

std::optional<core::MetricMatch> declared_metric(const ComparedRun& run, const std::string& flat_name) {
  // Node ids hold no '.', so the first one ends the node part; metric names may hold more.
  const auto dot = flat_name.find('.');
  if (dot == std::string::npos) return std::nullopt;
  const auto specs = run.declared_metrics.find(flat_name.substr(0, dot));
  if (specs == run.declared_metrics.end()) return std::nullopt;
  return core::find_metric_spec(specs->second, std::string_view(flat_name).substr(dot + 1));
}

std::optional<core::MetricMatch> declared_metric(const CompareReport& report, const std::string& flat_name) {
  for (const ComparedRun& run : report.runs)
    if (auto match = declared_metric(run, flat_name)) return match;
  return std::nullopt;
}

bool is_per_frame_metric(const core::MetricMatch& match) { return match.placeholders.count("frame") > 0; }

std::string goal_text(MetricGoal goal) {
  switch (goal) {
    case MetricGoal::kLower: return "lower is better";
    case MetricGoal::kHigher: return "higher is better";
    case MetricGoal::kNone: break;
  }
  return "";
}

namespace {

// Stage columns and metric columns: the union over the runs, stages in node order of the first run
// that has them, metrics sorted.
struct Columns {
  std::vector<std::string> nodes;
  std::vector<std::string> metrics;
};

Columns columns_of(const CompareReport& report) {
  Columns c;
  std::set<std::string> seen_nodes, metrics;
  for (const ComparedRun& run : report.runs) {
    for (const core::StageTiming& t : run.result.timing)
      if (seen_nodes.insert(t.node_id).second) c.nodes.push_back(t.node_id);
    for (const auto& [name, value] : flat_metrics(run)) metrics.insert(name);
  }
  c.metrics.assign(metrics.begin(), metrics.end());
  return c;
}

const core::StageTiming* timing_of(const ComparedRun& run, const std::string& node) {
  for (const core::StageTiming& t : run.result.timing)
    if (t.node_id == node) return &t;
  return nullptr;
}

double frames_per_second(const core::RunResult& r) {
  return r.wall_ms > 0 ? static_cast<double>(r.frames) * 1000.0 / r.wall_ms : 0.0;
}


}  // namespace

std::string fixed_text(double v, int digits) {
  if (!std::isfinite(v)) return format_number(v);
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

std::string metric_text(double v) {
  if (!std::isfinite(v)) return format_number(v);
  if (v == std::floor(v) && std::abs(v) < 1e15) return fixed_text(v, 0);
  return fixed_text(v, std::abs(v) >= 100 ? 2 : 4);
}

std::string summary_csv(const CompareReport& report) {
  const Columns columns = columns_of(report);
  std::vector<std::string> header = {"pipeline",           "file",           "status",
                                     "frames",             "wall_ms",        "frames_per_second",
                                     "frame_median_ms",    "frame_p95_ms",   "latency_median_ms",
                                     "latency_p95_ms"};
  for (const std::string& node : columns.nodes) {
    header.push_back(node + ".p50_ms");
    header.push_back(node + ".p95_ms");
  }
  header.insert(header.end(), columns.metrics.begin(), columns.metrics.end());

  std::ostringstream out;
  const auto write_row = [&out](const std::vector<std::string>& cells) {
    for (size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << csv_field(cells[i]);
    out << "\n";
  };
  write_row(header);
  for (const ComparedRun& run : report.runs) {
    std::vector<std::string> row = {run.name, run.file.string(), to_string(run.status)};
    if (run.ran()) {
      const core::RunResult& r = run.result;
      const FrameTimes& ft = run.frame_times;
      for (double v : {static_cast<double>(r.frames), r.wall_ms, frames_per_second(r),
                       ft.compute.median_ms, ft.compute.p95_ms, ft.latency.median_ms, ft.latency.p95_ms})
        row.push_back(format_number(v));
    } else {
      row.resize(header.size() - columns.nodes.size() * 2 - columns.metrics.size());
    }
    for (const std::string& node : columns.nodes) {
      const core::StageTiming* t = timing_of(run, node);
      row.push_back(t ? format_number(t->p50_ms) : "");
      row.push_back(t ? format_number(t->p95_ms) : "");
    }
    const auto metrics = flat_metrics(run);
    for (const std::string& name : columns.metrics) {
      const auto it = metrics.find(name);
      row.push_back(it == metrics.end() ? "" : format_number(it->second));
    }
    write_row(row);
  }
  return out.str();
}

json summary_json(const CompareReport& report) {
  // NaN and infinities have no JSON form: null, as io.metrics_writer writes them.
  const auto number = [](double v) -> json { return std::isfinite(v) ? json(v) : json(nullptr); };
  json pipelines = json::array();
  for (const ComparedRun& run : report.runs) {
    json p = {{"name", run.name},
              {"file", run.file.string()},
              {"description", run.description},
              {"status", to_string(run.status)},
              {"error", run.error},
              {"output", run.run_dir.string()}};
    if (run.ran()) {
      const core::RunResult& r = run.result;
      p["frames"] = r.frames;
      p["wall_ms"] = number(r.wall_ms);
      p["frames_per_second"] = number(frames_per_second(r));
      const auto quantiles = [&](const Quantiles& q) {
        return json{{"median", number(q.median_ms)}, {"p95", number(q.p95_ms)}, {"samples", q.samples}};
      };
      p["frame_ms"] = quantiles(run.frame_times.compute);
      p["latency_ms"] = quantiles(run.frame_times.latency);
      json stages = json::array();
      for (const core::StageTiming& t : r.timing)
        stages.push_back({{"node", t.node_id},         {"stage", t.stage},
                          {"frames", t.frames},        {"mean_ms", number(t.mean_ms)},
                          {"p50_ms", number(t.p50_ms)}, {"p95_ms", number(t.p95_ms)},
                          {"max_ms", number(t.max_ms)}, {"total_ms", number(t.total_ms)}});
      p["stages"] = std::move(stages);
      json metrics = json::object();
      for (const auto& [node, values] : r.metrics) {
        json m = json::object();
        for (const auto& [name, value] : values) m[name] = number(value);
        metrics[node] = std::move(m);
      }
      p["metrics"] = std::move(metrics);
    }
    // What the stages declare about their metrics, so that tools need not guess from the names.
    json declared = json::object();
    for (const auto& [node, specs] : run.declared_metrics) {
      json list = json::array();
      for (const MetricSpec& spec : specs)
        list.push_back({{"name", spec.name}, {"unit", spec.unit}, {"goal", to_string(spec.goal)}, {"doc", spec.doc}});
      if (!list.empty()) declared[node] = std::move(list);
    }
    p["declared_metrics"] = std::move(declared);
    pipelines.push_back(std::move(p));
  }
  json j = {{"created", report.created_utc},
            {"frames_limit", report.frames_limit ? json(*report.frames_limit) : json(nullptr)},
            {"overrides", report.overrides},
            {"same_input", report.inputs.same},
            {"input_sources", report.inputs.sources},
            {"input_check", report.inputs.message},
            {"pipelines", std::move(pipelines)}};
  return j;
}

void print_summary(const CompareReport& report, std::ostream& out) {
  TextTable runs({"pipeline", "status", "frames", "frame p50 ms", "frame p95 ms", "latency p50 ms",
                  "latency p95 ms", "frames/s"});
  for (const ComparedRun& run : report.runs) {
    if (!run.ran()) {
      runs.add_row({run.name, to_string(run.status)});
      continue;
    }
    const FrameTimes& ft = run.frame_times;
    runs.add_row({run.name, to_string(run.status), std::to_string(run.result.frames),
                  fixed_text(ft.compute.median_ms), fixed_text(ft.compute.p95_ms), fixed_text(ft.latency.median_ms),
                  fixed_text(ft.latency.p95_ms), fixed_text(frames_per_second(run.result), 1)});
  }
  runs.print(out);

  TextTable stages({"pipeline", "node", "stage", "frames", "p50 ms", "p95 ms"});
  for (const ComparedRun& run : report.runs)
    for (const core::StageTiming& t : run.result.timing)
      stages.add_row({run.name, t.node_id, t.stage, std::to_string(t.frames), fixed_text(t.p50_ms),
                      fixed_text(t.p95_ms)});
  if (!stages.empty()) {
    out << "\n";
    stages.print(out);
  }

  const Columns columns = columns_of(report);
  std::vector<std::string> header = {"metric"};
  for (const ComparedRun& run : report.runs) header.push_back(run.name);
  header.insert(header.begin() + 1, {"unit", "better"});
  TextTable metrics(header);
  std::vector<std::map<std::string, double>> flat;
  for (const ComparedRun& run : report.runs) flat.push_back(flat_metrics(run));
  std::size_t per_frame = 0;
  for (const std::string& name : columns.metrics) {
    const auto declared = declared_metric(report, name);
    if (declared && is_per_frame_metric(*declared)) {
      ++per_frame;
      continue;
    }
    std::vector<std::string> row = {name, declared ? declared->spec->unit : "",
                                    declared && declared->spec->goal != MetricGoal::kNone
                                        ? to_string(declared->spec->goal)
                                        : ""};
    for (const auto& values : flat) {
      const auto it = values.find(name);
      row.push_back(it == values.end() ? "-" : metric_text(it->second));
    }
    metrics.add_row(std::move(row));
  }
  if (!metrics.empty()) {
    out << "\n";
    metrics.print(out);
  }
  if (per_frame)
    out << "(" << per_frame << " per-frame metrics are in summary.csv/json and plotted in index.html)\n";
}

}  // namespace visionpipe::cli::compare
