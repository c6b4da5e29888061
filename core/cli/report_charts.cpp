// `visionpipe compare`: the report's charts, drawn by gnuplot as SVG.
//
// One gnuplot script (gnuplot_script.hpp) writes every chart into the scratch folder; the SVGs
// are read back and the folder removed. Each pipeline keeps its colour in every chart.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>
#include <tuple>
#include <system_error>

#include "compare.hpp"
#include "gnuplot_script.hpp"
#include "visionpipe/error.hpp"

namespace visionpipe::cli::compare {

namespace fs = std::filesystem;

std::optional<fs::path> find_gnuplot() {
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  std::istringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / "gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return std::nullopt;
}

namespace {

constexpr std::size_t kMaxBarsPerChart = 12;  // metrics per error chart; more go to the next chart

std::string metric_part(const std::string& flat_name) {
  const auto dot = flat_name.find('.');
  return dot == std::string::npos ? flat_name : flat_name.substr(dot + 1);
}
std::string node_part(const std::string& flat_name) { return flat_name.substr(0, flat_name.find('.')); }

// How a declared unit reads on an axis.
std::string unit_label(const std::string& unit) {
  if (unit == "pct") return "%";
  return unit;
}

// "Node 'score', in % (lower is better)", "Node 'locate', per frame, in mm (lower is better)":
// what a chart of declared metrics shows.
std::string chart_title(const std::string& node, const std::string& what, const std::string& unit, MetricGoal goal) {
  std::string title = "Node '" + node + "'";
  if (!what.empty()) title += ", " + what;
  if (!unit.empty()) title += ", in " + unit_label(unit);
  if (goal != MetricGoal::kNone) title += " (" + goal_text(goal) + ")";
  return title;
}

}  // namespace

std::vector<Chart> render_charts(const CompareReport& report, const HtmlOptions& options) {
  std::vector<const ComparedRun*> ran;
  std::vector<std::pair<std::string, std::string>> series;  // name, colour
  for (size_t k = 0; k < report.runs.size(); ++k) {
    if (!report.runs[k].ran()) continue;
    ran.push_back(&report.runs[k]);
    series.emplace_back(report.runs[k].name, palette_colour(k));
  }
  if (ran.empty()) return {};

  GnuplotScript script(options.scratch_dir);

  // Time per frame: compute (sum of the stages) and latency, median and p95.
  {
    const std::vector<std::string> rows = {"compute median", "compute p95", "latency median", "latency p95"};
    std::vector<std::vector<double>> values(rows.size());
    for (const ComparedRun* run : ran) {
      const FrameTimes& t = run->frame_times;
      const bool any = t.compute.samples > 0;
      values[0].push_back(any ? t.compute.median_ms : NAN);
      values[1].push_back(any ? t.compute.p95_ms : NAN);
      values[2].push_back(any ? t.latency.median_ms : NAN);
      values[3].push_back(any ? t.latency.p95_ms : NAN);
    }
    script.bars("Time per frame (ms)", "ms", rows, series, values, false);
  }

  // Time per stage: the median process() time of each node id.
  {
    std::vector<std::string> nodes;
    std::set<std::string> seen;
    for (const ComparedRun* run : ran)
      for (const core::StageTiming& t : run->result.timing)
        if (seen.insert(t.node_id).second) nodes.push_back(t.node_id);
    std::vector<std::vector<double>> values;
    for (const std::string& node : nodes) {
      std::vector<double> row;
      for (const ComparedRun* run : ran) {
        double v = NAN;
        for (const core::StageTiming& t : run->result.timing)
          if (t.node_id == node && t.frames > 0) v = t.p50_ms;
        row.push_back(v);
      }
      values.push_back(std::move(row));
    }
    if (!nodes.empty()) script.bars("Median time per stage (ms)", "ms", nodes, series, values, nodes.size() > 6);
  }

  // Metrics whose declaration says which way is better, one chart per node, unit and goal (at most
  // kMaxBarsPerChart metrics each); kNone metrics (counts, settings) are in the tables only.
  {
    std::vector<std::map<std::string, double>> flat;
    for (const ComparedRun* run : ran) flat.push_back(flat_metrics(*run));
    struct Group {
      std::string node;
      std::string unit;
      MetricGoal goal;
      bool operator<(const Group& o) const {
        return std::tie(node, unit, goal) < std::tie(o.node, o.unit, o.goal);
      }
    };
    std::map<Group, std::vector<std::string>> groups;
    std::set<std::string> seen;
    for (size_t k = 0; k < ran.size(); ++k)
      for (const auto& [name, value] : flat[k]) {
        const auto declared = declared_metric(*ran[k], name);
        if (!declared || declared->spec->goal == MetricGoal::kNone || is_per_frame_metric(*declared)) continue;
        if (seen.insert(name).second)
          groups[{node_part(name), declared->spec->unit, declared->spec->goal}].push_back(name);
      }
    for (auto& [group, names] : groups) {
      std::sort(names.begin(), names.end());
      const size_t parts = (names.size() + kMaxBarsPerChart - 1) / kMaxBarsPerChart;
      for (size_t part = 0; part < parts; ++part) {
        std::vector<std::string> rows;
        std::vector<std::vector<double>> values;
        for (size_t i = part * kMaxBarsPerChart; i < std::min(names.size(), (part + 1) * kMaxBarsPerChart); ++i) {
          rows.push_back(metric_part(names[i]));
          std::vector<double> row;
          for (const auto& metrics : flat) {
            const auto it = metrics.find(names[i]);
            row.push_back(it == metrics.end() ? NAN : it->second);
          }
          values.push_back(std::move(row));
        }
        std::string title = chart_title(group.node, "", group.unit, group.goal);
        if (parts > 1) title += " (" + std::to_string(part + 1) + "/" + std::to_string(parts) + ")";
        script.bars(title, unit_label(group.unit), rows, series, values, true);
      }
    }
  }

  // Per-frame series: metrics whose declaration is a pattern with a {frame} placeholder, one chart
  // per node, unit and goal; one line per run and per value of the other placeholders. Only what
  // the stages declare: the core reads no stage's files or column names.
  {
    struct SeriesChart {
      std::string node, unit;
      MetricGoal goal = MetricGoal::kNone;
      std::vector<std::string> names, colours;
      std::vector<std::vector<std::pair<double, double>>> points;
    };
    std::map<std::string, SeriesChart> charts;  // "node/unit/goal" -> chart, in that order
    for (size_t k = 0; k < ran.size(); ++k) {
      std::map<std::string, std::map<std::string, std::vector<std::pair<double, double>>>> by_chart;
      std::map<std::string, SeriesChart> heads;
      for (const auto& [node, metrics] : ran[k]->result.metrics)
        for (const auto& [name, value] : metrics) {
          const auto declared = declared_metric(*ran[k], node + "." + name);
          if (!declared || !is_per_frame_metric(*declared)) continue;
          const std::string key = node + "/" + declared->spec->unit + "/" + to_string(declared->spec->goal);
          heads[key] = SeriesChart{node, declared->spec->unit, declared->spec->goal, {}, {}, {}};
          std::string line;  // the other placeholders: "id 3"
          for (const auto& [placeholder, text] : declared->placeholders)
            if (placeholder != "frame") line += (line.empty() ? "" : ", ") + placeholder + " " + text;
          by_chart[key][line].emplace_back(std::stod(declared->placeholders.at("frame")), value);
        }
      for (auto& [key, lines] : by_chart) {
        SeriesChart& chart = charts.try_emplace(key, heads[key]).first->second;
        for (auto& [line, pts] : lines) {
          std::sort(pts.begin(), pts.end());
          chart.names.push_back(lines.size() == 1 && line.empty() ? ran[k]->name : ran[k]->name + " (" + line + ")");
          chart.colours.push_back(series[k].second);
          chart.points.push_back(std::move(pts));
        }
      }
    }
    for (const auto& entry : charts) {
      const SeriesChart& chart = entry.second;
      const std::string title = chart_title(chart.node, "per frame", chart.unit, chart.goal);
      script.lines(title, "frame", unit_label(chart.unit), chart.names, chart.colours, chart.points);
    }
  }

  std::error_code ec;
  fs::create_directories(options.scratch_dir, ec);
  if (ec) VP_THROW("cannot create folder '" << options.scratch_dir.string() << "': " << ec.message());
  return script.run(options.gnuplot);
}

}  // namespace visionpipe::cli::compare
