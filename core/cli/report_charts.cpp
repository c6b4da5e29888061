// `visionpipe compare`: the report's charts, drawn by gnuplot as SVG.
//
// One gnuplot script (data as inline datablocks) writes every chart into the scratch folder; the
// SVGs are read back and the folder removed. Each pipeline keeps its colour in every chart.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>
#include <system_error>

#include "compare.hpp"
#include "visionpipe/error.hpp"
#include "visionpipe/io.hpp"

extern char** environ;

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

// Tableau 10: distinct on screen and in print; pipeline k gets kPalette[k % 10].
constexpr const char* kPalette[] = {"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f",
                                    "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};
constexpr std::size_t kMaxBarsPerChart = 12;  // metrics per error chart; more go to the next chart

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += (c == '\n' ? ' ' : c);
  }
  return out + "\"";
}

std::string number(double v) { return std::isfinite(v) ? format_number(v) : "NaN"; }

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

class ScriptBuilder {
 public:
  explicit ScriptBuilder(fs::path dir) : dir_(std::move(dir)) {}

  // A clustered bar chart: one cluster per row label, one bar per series (pipeline).
  void bars(const std::string& title, const std::string& ylabel, const std::vector<std::string>& rows,
            const std::vector<std::pair<std::string, std::string>>& series,  // name, colour
            const std::vector<std::vector<double>>& values,                  // [row][series]
            bool rotate_labels) {
    // gnuplot refuses a plot with no valid point (e.g. every run stopped before its first frame):
    // such a chart would say nothing anyway.
    bool any_value = false;
    for (const auto& row : values)
      for (double v : row) any_value = any_value || std::isfinite(v);
    if (!any_value) return;
    const std::string block = "$bars" + std::to_string(charts_.size());
    script_ << block << " << EOD\n";
    for (size_t r = 0; r < rows.size(); ++r) {
      script_ << quoted(rows[r]);
      for (double v : values[r]) script_ << " " << number(v);
      script_ << "\n";
    }
    script_ << "EOD\n";
    begin_chart(title);
    script_ << "set style data histograms\nset style histogram clustered gap 1\n"
            << "set style fill solid 1.0 border rgb \"#333333\"\nset boxwidth 0.9\n"
            << "set yrange [0:*]\nset ylabel " << quoted(ylabel) << "\nunset xlabel\n"
            << (rotate_labels ? "set xtics rotate by -25 nomirror\n" : "set xtics norotate nomirror\n")
            << "plot ";
    for (size_t s = 0; s < series.size(); ++s)
      script_ << (s ? ", '' " : block + " ") << "using " << s + 2 << (s ? "" : ":xtic(1)") << " title "
              << quoted(series[s].first) << " lc rgb " << quoted(series[s].second);
    script_ << "\n";
    end_chart();
  }

  // Lines: one (x, y) series each.
  void lines(const std::string& title, const std::string& xlabel, const std::string& ylabel,
             const std::vector<std::string>& names, const std::vector<std::string>& colours,
             const std::vector<std::vector<std::pair<double, double>>>& points) {
    std::vector<std::string> blocks;
    for (size_t s = 0; s < points.size(); ++s) {
      blocks.push_back("$line" + std::to_string(charts_.size()) + "_" + std::to_string(s));
      script_ << blocks.back() << " << EOD\n";
      for (const auto& [x, y] : points[s]) script_ << number(x) << " " << number(y) << "\n";
      script_ << "EOD\n";
    }
    begin_chart(title);
    // Frame indices are integers: one tic per frame while that stays readable.
    double max_x = 0;
    for (const auto& series_points : points)
      for (const auto& point : series_points) max_x = std::max(max_x, point.first);
    script_ << "set style data linespoints\nset yrange [0:*]\nset xtics norotate nomirror "
            << (max_x <= 20 ? "1" : "autofreq") << "\nset format x \"%g\"\n"
            << "set xlabel " << quoted(xlabel) << "\nset ylabel " << quoted(ylabel) << "\nplot ";
    for (size_t s = 0; s < points.size(); ++s)
      script_ << (s ? ", " : "") << blocks[s] << " using 1:2 title " << quoted(names[s])
              << " lw 2 pt 7 ps 0.6 lc rgb " << quoted(colours[s]);
    script_ << "\n";
    end_chart();
  }

  bool empty() const { return charts_.empty(); }

  std::vector<Chart> run(const fs::path& gnuplot) {
    const fs::path script_file = dir_ / "charts.gp";
    const fs::path log_file = dir_ / "gnuplot.log";
    write_file_atomically(script_file, script_.str());

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    std::string program = gnuplot.string(), script_arg = script_file.string();
    char* argv[] = {program.data(), script_arg.data(), nullptr};
    pid_t pid = 0;
    const int spawn_error = ::posix_spawn(&pid, program.c_str(), &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawn_error != 0)
      VP_THROW("cannot start gnuplot '" << program << "': " << std::generic_category().message(spawn_error));
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::ifstream log(log_file);
      std::ostringstream text;
      text << log.rdbuf();
      VP_THROW("gnuplot failed drawing the report's charts (script " << script_file.string()
                                                                     << "): " << text.str());
    }
    for (Chart& chart : charts_) {
      const fs::path svg_file = dir_ / chart.svg;  // the file name until read
      std::ifstream in(svg_file, std::ios::binary);
      if (!in) VP_THROW("gnuplot wrote no '" << svg_file.string() << "'");
      std::ostringstream svg;
      svg << in.rdbuf();
      chart.svg = svg.str();
    }
    return std::move(charts_);
  }

 private:
  void begin_chart(const std::string& title) {
    const std::string file = "chart" + std::to_string(charts_.size()) + ".svg";
    charts_.push_back({title, file});
    script_ << "reset\n"  // each chart from the same defaults (datablocks stay)
            << "set terminal svg size 900,400 dynamic noenhanced font \"sans,12\" background rgb \"white\"\n"
            << "set datafile missing \"NaN\"\nset key outside right top noenhanced\nset grid ytics\n"
            << "set output " << quoted((dir_ / file).string()) << "\n";
  }
  void end_chart() { script_ << "unset output\n"; }

  fs::path dir_;
  std::ostringstream script_;
  std::vector<Chart> charts_;
};

}  // namespace

std::vector<Chart> render_charts(const CompareReport& report, const HtmlOptions& options) {
  std::vector<const ComparedRun*> ran;
  std::vector<std::pair<std::string, std::string>> series;  // name, colour
  for (size_t k = 0; k < report.runs.size(); ++k) {
    if (!report.runs[k].ran()) continue;
    ran.push_back(&report.runs[k]);
    series.emplace_back(report.runs[k].name, kPalette[k % std::size(kPalette)]);
  }
  if (ran.empty()) return {};

  ScriptBuilder script(options.scratch_dir);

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
