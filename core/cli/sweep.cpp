// `visionpipe sweep P.yaml [Q.yaml ...] --over NODE.KEY=SPEC [--with NODE.KEY=SPEC] ... --report DIR`:
// run pipelines over a grid (or random samples) of parameter values and write how their metrics
// change: DIR/sweep.csv and DIR/sweep.json (one row per run: the swept values, every metric, the
// time), DIR/summary.csv (mean, spread, min and max over the repeats of each point), DIR/index.html
// (a line chart per swept parameter and metric, one line per pipeline, error bars over repeats) and
// every run's folder DIR/runs/<pipeline>/p<point>-r<repeat>/; the charts also as DIR/charts/*.svg.
//
// SPEC is `a:b:step` (a to b inclusive; whole numbers stay whole, for int parameters) or a list
// `v1,v2,...` of YAML values (commas inside [] or {} belong to the value). Each --over is one axis
// of the grid; a --with right after it varies together with it (the same number of values), for
// parameters that must follow the swept one (a disparity range that follows the target's distance);
// an --over key without a dot is a label that sets nothing itself, only its --with keys do; a --with
// key written PIPELINE:NODE.KEY applies to that pipeline only (its name in the report), for
// pipelines whose nodes differ.
// --samples N draws N random points instead of the grid: a range axis uniformly in [a, b], a list
// axis (or an axis with --with) one of its values. --repeat N runs every point N times; repeat r sets
// every int parameter named `seed` of every node to S + r (S from --seed, default 1) — the core
// reads no other parameter name, and a pipeline without one gets N identical runs, with a warning.
// Without --seed and --repeat the seeds are the pipeline's own, so that a sweep's point gives what
// `run` with the same --set gives.
//
// Each run is a child process (child_run.hpp), --jobs of them at once, its log lines in its folder's
// run.log. A point that fails to
// validate or run is reported and the others go on (exit status 1). Ctrl-C stops the runs in
// progress after their frames in flight, starts no new one, and writes the tables and the page of
// what finished (exit status 130).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "child_run.hpp"
#include "cli.hpp"
#include "compare.hpp"
#include "gnuplot_script.hpp"
#include "visionpipe/core/pipeline.hpp"
#include "visionpipe/io.hpp"

namespace visionpipe::cli {

namespace fs = std::filesystem;
using compare::ComparedRun;
using compare::RunStatus;

namespace {

constexpr std::size_t kMaxPoints = 100000;  // a typo in a step (0.0001 for 0.1) must not start a million runs

// One swept parameter: its NODE.KEY and the value texts (YAML) of the grid.
struct SweptKey {
  std::string key;                  // "node.param"
  std::string pipeline;             // "PIPELINE:node.param": only that pipeline's runs (its name); empty = all
  std::vector<std::string> values;  // as --set would take them
  bool range = false;               // from a:b:step
  double low = 0, high = 0;         // the range's ends (for --samples)
  bool whole = false;               // a, b and step are whole numbers: values stay integers
};

// An --over key without a dot names the axis (its values are the charts' x) and sets no parameter:
// its --with keys do (`--over distance_m=0.5,1 --with scene.offset_m=[-0.2,0,0],[0.3,0,0]`).
bool is_label(const SweptKey& key) { return key.key.find('.') == std::string::npos; }

std::string scoped_name(const SweptKey& key) { return key.pipeline.empty() ? key.key : key.pipeline + ":" + key.key; }

// An axis of the grid: the --over key and the --with keys that follow it.
struct Axis {
  std::vector<SweptKey> keys;
  bool numeric = true;  // every value of the first key reads as a number: a numeric x axis
};

// One point: per axis the value text of each of its keys, and the x position of the point on each
// axis's chart (the number, or the index among the axis's values when they are not numbers).
struct Point {
  std::vector<std::vector<std::string>> values;  // [axis][key]
  std::vector<double> x;                         // [axis]
  std::vector<std::size_t> grid_index;           // [axis]: index among the axis's values (samples of a range: none)
};

struct SweepRun {
  std::size_t pipeline = 0, point = 0, repeat = 0;
  std::optional<std::int64_t> seed;
  std::vector<std::string> overrides;
  bool valid = false;
  ComparedRun run;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::optional<double> as_number(const std::string& text) {
  const std::string t = trim(text);
  if (t.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

bool is_whole_text(const std::string& text) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  for (size_t i = (t[0] == '-' || t[0] == '+') ? 1 : 0; i < t.size(); ++i)
    if (t[i] < '0' || t[i] > '9') return false;
  return t.size() > ((t[0] == '-' || t[0] == '+') ? 1u : 0u);
}

// Splits at commas outside [] {} and quotes.
std::vector<std::string> split_top_level(const std::string& text) {
  std::vector<std::string> out;
  std::string current;
  int depth = 0;
  char quote = 0;
  for (char c : text) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      out.push_back(trim(current));
      current.clear();
      continue;
    }
    current += c;
  }
  out.push_back(trim(current));
  return out;
}

// "node.key=SPEC" -> the key and its values; throws a usage message naming the option.
SweptKey parse_swept_key(const std::string& option, const std::string& text) {
  const auto eq = text.find('=');
  const std::string where = option + " '" + text + "'";
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument(where + ": expected NODE.KEY=a:b:step or NODE.KEY=v1,v2,...");
  SweptKey key;
  key.key = trim(text.substr(0, eq));
  if (const auto colon = key.key.find(':'); colon != std::string::npos) {
    key.pipeline = key.key.substr(0, colon);
    key.key = key.key.substr(colon + 1);
    if (key.pipeline.empty() || option == "--over")
      throw std::invalid_argument(where + ": only a --with key may name a pipeline (PIPELINE:NODE.KEY)");
  }
  const auto dot = key.key.find('.');
  const bool label = dot == std::string::npos && option == "--over";
  if (!label && (dot == std::string::npos || dot == 0 || dot + 1 == key.key.size()))
    throw std::invalid_argument(where + ": the key must be NODE.KEY, e.g. match.num_disparities" +
                                std::string(option == "--over" ? " (or a label without a dot, with --with keys)" : ""));
  const std::string spec = text.substr(eq + 1);

  // a:b:step, when the three parts are numbers.
  std::vector<std::string> parts;
  {
    std::string part;
    std::istringstream in(spec);
    while (std::getline(in, part, ':')) parts.push_back(part);
  }
  if (parts.size() == 3 && as_number(parts[0]) && as_number(parts[1]) && as_number(parts[2])) {
    const double a = *as_number(parts[0]), b = *as_number(parts[1]), step = *as_number(parts[2]);
    if (!(step > 0)) throw std::invalid_argument(where + ": the step must be > 0");
    if (b < a) throw std::invalid_argument(where + ": the range's end is below its start");
    const double count = std::floor((b - a) / step + 1e-9) + 1;
    if (count > static_cast<double>(kMaxPoints))
      throw std::invalid_argument(where + ": " + format_number(count) + " values, more than " +
                                  std::to_string(kMaxPoints));
    key.range = true;
    key.low = a;
    key.high = b;
    key.whole = is_whole_text(parts[0]) && is_whole_text(parts[1]) && is_whole_text(parts[2]);
    for (std::size_t k = 0; k < static_cast<std::size_t>(count); ++k) {
      // a + k * step, not repeated addition: 0.1 + 0.1 + 0.1 is not 0.3.
      const double v = a + static_cast<double>(k) * step;
      key.values.push_back(key.whole ? std::to_string(static_cast<long long>(std::llround(v)))
                                     : format_number(std::round(v * 1e12) / 1e12));
    }
    return key;
  }
  key.values = split_top_level(spec);
  for (const std::string& v : key.values)
    if (v.empty()) throw std::invalid_argument(where + ": an empty value in the list");
  return key;
}

std::vector<Axis> parse_axes(const std::vector<std::pair<bool, std::string>>& specs) {
  std::vector<Axis> axes;
  std::set<std::string> seen;
  for (const auto& [is_over, text] : specs) {
    const std::string option = is_over ? "--over" : "--with";
    SweptKey key = parse_swept_key(option, text);
    if (!seen.insert(key.pipeline + ":" + key.key).second)
      throw std::invalid_argument(option + " '" + text + "': " + key.key + " is swept twice");
    if (is_over) {
      axes.push_back(Axis{{std::move(key)}});
      continue;
    }
    if (axes.empty()) throw std::invalid_argument("--with '" + text + "': must follow an --over");
    const SweptKey& first = axes.back().keys.front();
    if (key.values.size() != first.values.size())
      throw std::invalid_argument("--with '" + text + "': " + std::to_string(key.values.size()) +
                                  " values, but --over " + first.key + " has " + std::to_string(first.values.size()));
    axes.back().keys.push_back(std::move(key));
  }
  for (Axis& axis : axes) {
    if (is_label(axis.keys.front()) && axis.keys.size() == 1)
      throw std::invalid_argument("--over '" + axis.keys.front().key +
                                  "=...': a label (no dot) sets nothing itself; give the parameters it stands "
                                  "for with --with NODE.KEY=...");
    for (const std::string& v : axis.keys.front().values) axis.numeric = axis.numeric && as_number(v).has_value();
  }
  return axes;
}

double x_of(const Axis& axis, std::size_t index) {
  return axis.numeric ? *as_number(axis.keys.front().values[index]) : static_cast<double>(index);
}

// Every combination of the axes' values, the first axis varying slowest.
std::vector<Point> grid_points(const std::vector<Axis>& axes) {
  double total = 1;
  for (const Axis& axis : axes) total *= static_cast<double>(axis.keys.front().values.size());
  if (total > static_cast<double>(kMaxPoints))
    throw std::invalid_argument("the grid has " + format_number(total) + " points, more than " +
                                std::to_string(kMaxPoints) + " (use --samples N)");
  std::vector<Point> points(1);
  for (const Axis& axis : axes) {
    std::vector<Point> next;
    for (const Point& p : points)
      for (std::size_t k = 0; k < axis.keys.front().values.size(); ++k) {
        Point q = p;
        std::vector<std::string> values;
        for (const SweptKey& key : axis.keys) values.push_back(key.values[k]);
        q.values.push_back(std::move(values));
        q.x.push_back(x_of(axis, k));
        q.grid_index.push_back(k);
        next.push_back(std::move(q));
      }
    points = std::move(next);
  }
  return points;
}

// N random points: a range axis without --with uniformly in [a, b] (whole numbers for a whole
// range), any other axis one of its values. std::mt19937_64 is the same on every platform; the
// draws are made here with its raw output, not std::uniform_*_distribution (whose results the
// standard leaves to the library).
std::vector<Point> sampled_points(const std::vector<Axis>& axes, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  const auto unit = [&engine] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };  // [0, 1)
  std::vector<Point> points;
  for (std::size_t n = 0; n < count; ++n) {
    Point p;
    for (const Axis& axis : axes) {
      const SweptKey& first = axis.keys.front();
      std::vector<std::string> values;
      if (first.range && axis.keys.size() == 1) {
        double v = first.low + unit() * (first.high - first.low);
        if (first.whole) v = std::floor(first.low + unit() * (first.high - first.low + 1));
        values.push_back(first.whole ? std::to_string(static_cast<long long>(v)) : format_number(v));
        p.x.push_back(v);
        p.grid_index.push_back(SIZE_MAX);
      } else {
        const auto k = static_cast<std::size_t>(unit() * static_cast<double>(first.values.size()));
        for (const SweptKey& key : axis.keys) values.push_back(key.values[k]);
        p.x.push_back(x_of(axis, k));
        p.grid_index.push_back(k);
      }
      p.values.push_back(std::move(values));
    }
    points.push_back(std::move(p));
  }
  return points;
}

std::string point_label(const std::vector<Axis>& axes, const Point& p, std::optional<std::size_t> except_axis = {}) {
  std::string out;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    if (except_axis && *except_axis == a) continue;
    for (std::size_t k = 0; k < axes[a].keys.size(); ++k)
      if (axes[a].keys[k].pipeline.empty()) out += (out.empty() ? "" : ", ") + axes[a].keys[k].key + "=" + p.values[a][k];
  }
  return out;
}

// The int parameters named `seed`, as "node.seed" keys.
std::vector<std::string> seed_keys(const core::ValidatedPipeline& pipeline) {
  std::vector<std::string> out;
  for (const core::ResolvedNode& node : pipeline.nodes)
    for (const ParamSpec& spec : node.stage->info.contract.params)
      if (spec.name == "seed" && spec.type == ParamType::kInt) out.push_back(node.id + ".seed");
  return out;
}

struct Stats {
  std::size_t n = 0;
  double mean = NAN, stddev = NAN, min = NAN, max = NAN;
};

Stats stats_of(const std::vector<double>& values) {
  Stats s;
  for (double v : values)
    if (std::isfinite(v)) {
      s.min = s.n ? std::min(s.min, v) : v;
      s.max = s.n ? std::max(s.max, v) : v;
      ++s.n;
    }
  if (s.n == 0) return s;
  double sum = 0;
  for (double v : values)
    if (std::isfinite(v)) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  if (s.n > 1) {
    double squares = 0;
    for (double v : values)
      if (std::isfinite(v)) squares += (v - s.mean) * (v - s.mean);
    s.stddev = std::sqrt(squares / static_cast<double>(s.n - 1));
  }
  return s;
}

std::string number_cell(double v) { return std::isfinite(v) ? format_number(v) : ""; }

nlohmann::json number_json(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

struct Reference {
  std::string metric;
  compare::GnuplotScript::Reference line;
};

Reference parse_reference(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || text.find('.') > eq)
    throw std::invalid_argument("--reference '" + text + "': expected NODE.METRIC=VALUE[:LABEL]");
  Reference ref;
  ref.metric = trim(text.substr(0, eq));
  std::string rest = text.substr(eq + 1);
  const auto colon = rest.find(':');
  const std::string value = rest.substr(0, colon);
  const auto number = as_number(value);
  if (!number) throw std::invalid_argument("--reference '" + text + "': '" + value + "' is not a number");
  ref.line.y = *number;
  ref.line.label = colon == std::string::npos ? "reference " + trim(value) : trim(rest.substr(colon + 1));
  return ref;
}

// --- what is written -----------------------------------------------------------------------------

struct SweepTables {
  std::vector<std::string> metrics;  // "node.metric", the union over the runs, per-frame series left out
  std::vector<std::string> plotted;  // charted: --plot, or every metric whose declaration has a goal
};

SweepTables table_columns(const std::vector<SweepRun>& runs, const std::vector<std::string>& plots) {
  SweepTables t;
  std::set<std::string> metrics, plotted;
  for (const SweepRun& r : runs) {
    if (!r.run.ran()) continue;
    for (const auto& [name, value] : compare::flat_metrics(r.run)) {
      const auto declared = compare::declared_metric(r.run, name);
      if (declared && compare::is_per_frame_metric(*declared)) continue;
      metrics.insert(name);
      if (plots.empty() && declared && declared->spec->goal != MetricGoal::kNone) plotted.insert(name);
    }
  }
  t.metrics.assign(metrics.begin(), metrics.end());
  if (plots.empty()) t.plotted.assign(plotted.begin(), plotted.end());
  else t.plotted = plots;
  return t;
}

double metric_of(const SweepRun& r, const std::string& flat) {
  const auto dot = flat.find('.');
  const auto node = r.run.result.metrics.find(flat.substr(0, dot));
  if (node == r.run.result.metrics.end()) return NAN;
  const auto value = node->second.find(flat.substr(dot + 1));
  return value == node->second.end() ? NAN : value->second;
}

std::string sweep_csv(const std::vector<SweepRun>& runs, const std::vector<std::string>& names,
                      const std::vector<Axis>& axes, const std::vector<Point>& points, const SweepTables& t) {
  std::ostringstream out;
  std::vector<std::string> header = {"pipeline", "point", "repeat", "seed"};
  for (const Axis& axis : axes)
    for (const SweptKey& key : axis.keys) header.push_back(scoped_name(key));
  for (const char* h : {"status", "frames", "wall_ms"}) header.emplace_back(h);
  header.insert(header.end(), t.metrics.begin(), t.metrics.end());
  header.emplace_back("error");
  const auto row = [&out](const std::vector<std::string>& cells) {
    for (size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << csv_field(cells[i]);
    out << "\n";
  };
  row(header);
  for (const SweepRun& r : runs) {
    std::vector<std::string> cells = {names[r.pipeline], std::to_string(r.point), std::to_string(r.repeat),
                                      r.seed ? std::to_string(*r.seed) : ""};
    for (const auto& values : points[r.point].values) cells.insert(cells.end(), values.begin(), values.end());
    cells.push_back(compare::to_string(r.run.status));
    cells.push_back(r.run.ran() ? std::to_string(r.run.result.frames) : "");
    cells.push_back(r.run.ran() ? number_cell(r.run.result.wall_ms) : "");
    for (const std::string& m : t.metrics) cells.push_back(r.run.ran() ? number_cell(metric_of(r, m)) : "");
    cells.push_back(r.run.error);
    row(cells);
  }
  return out.str();
}

// Runs of one pipeline at one point (the repeats), counted only when they ran to the end.
std::vector<const SweepRun*> finished_repeats(const std::vector<SweepRun>& runs, std::size_t pipeline, std::size_t point) {
  std::vector<const SweepRun*> out;
  for (const SweepRun& r : runs)
    if (r.pipeline == pipeline && r.point == point && r.run.status == RunStatus::kOk) out.push_back(&r);
  return out;
}

Stats point_stats(const std::vector<const SweepRun*>& repeats, const std::string& metric) {
  std::vector<double> values;
  for (const SweepRun* r : repeats) values.push_back(metric == "wall_ms" ? r->run.result.wall_ms : metric_of(*r, metric));
  return stats_of(values);
}

std::string summary_csv(const std::vector<SweepRun>& runs, const std::vector<std::string>& names,
                        const std::vector<Axis>& axes, const std::vector<Point>& points, const SweepTables& t) {
  std::ostringstream out;
  std::vector<std::string> columns = t.metrics;
  columns.emplace_back("wall_ms");
  std::vector<std::string> header = {"pipeline", "point"};
  for (const Axis& axis : axes)
    for (const SweptKey& key : axis.keys) header.push_back(scoped_name(key));
  header.emplace_back("runs_ok");
  for (const std::string& m : columns)
    for (const char* s : {"_mean", "_std", "_min", "_max"}) header.push_back(m + s);
  for (size_t i = 0; i < header.size(); ++i) out << (i ? "," : "") << csv_field(header[i]);
  out << "\n";
  for (std::size_t p = 0; p < names.size(); ++p)
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto repeats = finished_repeats(runs, p, i);
      std::vector<std::string> cells = {names[p], std::to_string(i)};
      for (const auto& values : points[i].values) cells.insert(cells.end(), values.begin(), values.end());
      cells.push_back(std::to_string(repeats.size()));
      for (const std::string& m : columns) {
        const Stats s = point_stats(repeats, m);
        for (double v : {s.mean, s.stddev, s.min, s.max}) cells.push_back(number_cell(v));
      }
      for (size_t k = 0; k < cells.size(); ++k) out << (k ? "," : "") << csv_field(cells[k]);
      out << "\n";
    }
  return out.str();
}

nlohmann::json sweep_json(const SweepCommand& cmd, const std::string& created, const std::vector<SweepRun>& runs,
                          const std::vector<std::string>& names, const std::vector<Axis>& axes,
                          const std::vector<Point>& points, const SweepTables& t) {
  nlohmann::json j;
  j["created_utc"] = created;
  j["pipelines"] = nlohmann::json::array();
  for (std::size_t p = 0; p < names.size(); ++p)
    j["pipelines"].push_back({{"name", names[p]}, {"file", cmd.pipelines[p].string()}});
  j["axes"] = nlohmann::json::array();
  for (const Axis& axis : axes) {
    nlohmann::json keys = nlohmann::json::array();
    for (const SweptKey& key : axis.keys)
      keys.push_back({{"key", key.key}, {"pipeline", key.pipeline}, {"values", key.values}});
    j["axes"].push_back({{"keys", keys}, {"numeric", axis.numeric}});
  }
  j["repeat"] = cmd.repeat;
  j["seed"] = cmd.seed ? nlohmann::json(*cmd.seed) : nlohmann::json(nullptr);
  j["samples"] = cmd.samples ? nlohmann::json(*cmd.samples) : nlohmann::json(nullptr);
  j["overrides"] = cmd.overrides;
  j["metrics"] = t.metrics;
  j["runs"] = nlohmann::json::array();
  for (const SweepRun& r : runs) {
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t a = 0; a < axes.size(); ++a)
      for (std::size_t k = 0; k < axes[a].keys.size(); ++k) values[scoped_name(axes[a].keys[k])] = points[r.point].values[a][k];
    nlohmann::json metrics = nlohmann::json::object();
    if (r.run.ran())
      for (const std::string& m : t.metrics) metrics[m] = number_json(metric_of(r, m));
    j["runs"].push_back({{"pipeline", names[r.pipeline]},
                         {"point", r.point},
                         {"repeat", r.repeat},
                         {"seed", r.seed ? nlohmann::json(*r.seed) : nlohmann::json(nullptr)},
                         {"values", values},
                         {"status", compare::to_string(r.run.status)},
                         {"error", r.run.error},
                         {"frames", r.run.ran() ? nlohmann::json(r.run.result.frames) : nlohmann::json(nullptr)},
                         {"wall_ms", r.run.ran() ? number_json(r.run.result.wall_ms) : nlohmann::json(nullptr)},
                         {"run_dir", r.run.run_dir.string()},
                         {"metrics", metrics}});
  }
  return j;
}

// One chart per axis and plotted metric: one line per pipeline and per combination of the other
// axes' grid values (with --samples, one line per pipeline: the other axes are random).
std::vector<compare::Chart> sweep_charts(const std::vector<SweepRun>& runs, const std::vector<std::string>& names,
                                         const std::vector<Axis>& axes, const std::vector<Point>& points,
                                         const SweepTables& t, const std::vector<Reference>& references, bool sampled,
                                         const fs::path& gnuplot, const fs::path& scratch) {
  compare::GnuplotScript script(scratch);
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const Axis& axis = axes[a];
    std::vector<std::string> x_labels;
    if (!axis.numeric) x_labels = axis.keys.front().values;
    // The axis's name; the parameters that follow it are listed on the page, not on the axis.
    std::string xlabel = axis.keys.front().key;
    const std::size_t followers = axis.keys.size() - 1;
    const std::string what = followers == 1 ? scoped_name(axis.keys[1]) : std::to_string(followers) + " parameters";
    if (is_label(axis.keys.front())) xlabel += " (sets " + what + ")";
    else if (followers > 0) xlabel += " (with " + what + ")";
    for (const std::string& metric : t.plotted) {
      std::vector<std::string> line_names, colours;
      std::vector<std::vector<compare::GnuplotScript::SpreadPoint>> lines;
      for (std::size_t p = 0; p < names.size(); ++p) {
        std::map<std::string, std::vector<compare::GnuplotScript::SpreadPoint>> by_rest;
        for (std::size_t i = 0; i < points.size(); ++i) {
          const Stats s = point_stats(finished_repeats(runs, p, i), metric);
          const std::string rest = sampled ? "" : point_label(axes, points[i], a);
          by_rest[rest].push_back({points[i].x[a], s.mean, s.stddev});
        }
        std::size_t shade = 0;
        for (auto& [rest, line] : by_rest) {
          std::sort(line.begin(), line.end(), [](const auto& l, const auto& r) { return l.x < r.x; });
          line_names.push_back(rest.empty() ? names[p] : names[p] + " (" + rest + ")");
          colours.emplace_back(compare::palette_colour(p + names.size() * shade++));
          lines.push_back(std::move(line));
        }
      }
      std::string ylabel = metric;
      for (const SweepRun& r : runs)
        if (const auto declared = compare::declared_metric(r.run, metric); declared && !declared->spec->unit.empty()) {
          ylabel += " (" + (declared->spec->unit == "pct" ? std::string("%") : declared->spec->unit) + ")";
          break;
        }
      std::vector<compare::GnuplotScript::Reference> refs;
      for (const Reference& r : references)
        if (r.metric == metric) refs.push_back(r.line);
      script.spread_lines(metric + " against " + axis.keys.front().key + " (mean; bars: standard deviation over repeats)",
                          xlabel, ylabel, line_names, colours, lines, x_labels, refs);
    }
  }
  if (script.empty()) return {};
  std::error_code ec;
  fs::create_directories(scratch, ec);
  if (ec) throw std::runtime_error("cannot create folder '" + scratch.string() + "': " + ec.message());
  return script.run(gnuplot);
}

// "03-evaluate.mean_error_mm-against-distance_m.svg": the chart's title up to its parenthesis.
std::string chart_file_name(std::size_t index, const std::string& title) {
  std::string slug;
  for (char ch : title.substr(0, title.find(" ("))) slug += ch == ' ' ? '-' : ch;
  char number[8];
  std::snprintf(number, sizeof number, "%02zu-", index);
  return number + compare::folder_name(slug) + ".svg";
}

std::string sweep_html(const SweepCommand& cmd, const std::string& created, const std::vector<SweepRun>& runs,
                       const std::vector<std::string>& names, const std::vector<Axis>& axes,
                       const std::vector<Point>& points, const SweepTables& t, const std::vector<compare::Chart>& charts) {
  using compare::html_escape;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>visionpipe sweep</title>\n<style>"
    << compare::kReportStyle << "</style>\n</head>\n<body>\n<h1>visionpipe sweep</h1>\n<p class=\"note\">"
    << html_escape(created) << "; " << names.size() << " pipeline" << (names.size() == 1 ? "" : "s") << ", "
    << points.size() << (cmd.samples ? " random points" : " points") << ", " << cmd.repeat << " repeat"
    << (cmd.repeat == 1 ? "" : "s") << " each; " << runs.size() << " runs";
  if (cmd.frames) h << "; at most " << *cmd.frames << " frames per run";
  for (const std::string& o : cmd.overrides) h << " <code>--set " << html_escape(o) << "</code>";
  h << "</p>\n<h2>Swept</h2>\n<ul>\n";
  for (const Axis& axis : axes) {
    h << "<li>";
    for (std::size_t k = 0; k < axis.keys.size(); ++k)
      h << (k ? " with " : "") << "<code>" << html_escape(scoped_name(axis.keys[k])) << "</code>";
    h << ": ";
    const SweptKey& first = axis.keys.front();
    if (cmd.samples && first.range && axis.keys.size() == 1)
      h << "uniform in [" << format_number(first.low) << ", " << format_number(first.high) << "]";
    else
      for (std::size_t k = 0; k < first.values.size(); ++k) h << (k ? ", " : "") << html_escape(first.values[k]);
    h << "</li>\n";
  }
  h << "</ul>\n";

  std::vector<const SweepRun*> failed;
  for (const SweepRun& r : runs)
    if (r.run.status != RunStatus::kOk) failed.push_back(&r);
  if (!failed.empty()) {
    h << "<h2>Runs that did not finish (" << failed.size() << ")</h2>\n<table><tr><th class=\"text\">pipeline</th>"
      << "<th>point</th><th>repeat</th><th class=\"text\">values</th><th class=\"text\">status</th><th class=\"text\">why</th></tr>\n";
    for (const SweepRun* r : failed)
      h << "<tr class=\"failed\"><td class=\"text\">" << html_escape(names[r->pipeline]) << "</td><td>" << r->point
        << "</td><td>" << r->repeat << "</td><td class=\"text\">" << html_escape(point_label(axes, points[r->point]))
        << "</td><td class=\"text\">" << compare::to_string(r->run.status) << "</td><td class=\"text\"><pre>"
        << html_escape(r->run.error) << "</pre></td></tr>\n";
    h << "</table>\n";
  }

  h << "<h2>Charts</h2>\n";
  if (charts.empty()) h << "<p class=\"note\">Nothing to chart: no run finished, or no metric declares which way is better.</p>\n";
  for (const compare::Chart& chart : charts)
    h << "<figure class=\"chart\"><figcaption>" << html_escape(chart.title)
      << "</figcaption><img src=\"data:image/svg+xml;base64," << compare::base64(chart.svg) << "\" alt=\""
      << html_escape(chart.title) << "\"></figure>\n";

  h << "<h2>Means over the repeats</h2>\n<table><tr><th class=\"text\">pipeline</th><th class=\"text\">point</th><th>runs ok</th>";
  for (const std::string& m : t.plotted) h << "<th>" << html_escape(m) << "</th>";
  h << "<th>wall ms</th></tr>\n";
  for (std::size_t p = 0; p < names.size(); ++p)
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto repeats = finished_repeats(runs, p, i);
      h << "<tr><td class=\"text\">" << html_escape(names[p]) << "</td><td class=\"text\">"
        << html_escape(point_label(axes, points[i])) << "</td><td>" << repeats.size() << "</td>";
      std::vector<std::string> columns = t.plotted;
      columns.emplace_back("wall_ms");
      for (const std::string& m : columns) {
        const Stats s = point_stats(repeats, m);
        h << "<td>" << (s.n ? compare::metric_text(s.mean) : "") << (s.n > 1 ? " ± " + compare::metric_text(s.stddev) : "")
          << "</td>";
      }
      h << "</tr>\n";
    }
  h << "</table>\n<p class=\"note\">Every run's values and metrics: sweep.csv, sweep.json; means, standard "
       "deviations, minima and maxima: summary.csv; each run's own files: runs/&lt;pipeline&gt;/p&lt;point&gt;-r&lt;repeat&gt;/.</p>\n"
       "</body>\n</html>\n";
  return h.str();
}

}  // namespace

int cmd_sweep(const GlobalOptions& global, const SweepCommand& cmd) {
  std::vector<Axis> axes;
  std::vector<Point> points;
  std::vector<Reference> references;
  try {
    if (cmd.axes.empty() || !cmd.axes.front().first)
      throw std::invalid_argument("name at least one --over NODE.KEY=SPEC (a --with follows an --over)");
    axes = parse_axes(cmd.axes);
    points = cmd.samples ? sampled_points(axes, *cmd.samples, static_cast<std::uint64_t>(cmd.seed.value_or(1)))
                         : grid_points(axes);
    for (const std::string& r : cmd.references) references.push_back(parse_reference(r));
    for (const std::string& m : cmd.plots)
      if (m.find('.') == std::string::npos || m.front() == '.' || m.back() == '.')
        throw std::invalid_argument("--plot '" + m + "': expected NODE.METRIC");
  } catch (const std::invalid_argument& e) {
    std::cerr << "sweep: " << e.what() << "\nRun with --help for more information.\n";
    return kExitUsage;
  }
  const double total_runs = static_cast<double>(points.size()) * static_cast<double>(cmd.repeat) *
                            static_cast<double>(cmd.pipelines.size());
  if (total_runs > static_cast<double>(kMaxPoints)) {
    std::cerr << "sweep: " << format_number(total_runs) << " runs, more than " << kMaxPoints << "\n";
    return kExitUsage;
  }

  const std::optional<fs::path> gnuplot = compare::find_gnuplot();
  if (!gnuplot) {
    std::cerr << "visionpipe: error: gnuplot not found on PATH; the report's charts are drawn with it "
                 "(Debian: apt-get install gnuplot-nox). Nothing was run.\n";
    return kExitFailure;
  }
  const auto registry = load_registry(global);
  const std::string created = compare::utc_now();
  const fs::path runs_root = cmd.report_dir / "runs";

  // Names, and the seed parameters of each pipeline (from its first point).
  std::set<std::string> taken;
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> seeds(cmd.pipelines.size());
  for (std::size_t p = 0; p < cmd.pipelines.size(); ++p) {
    names.push_back(compare::unique_run_name(cmd.pipelines[p], taken));
    // The pipeline as it is, or, when it needs a swept value to be valid, at the first point.
    core::ValidationResult first = validate_file(*registry, global.variables, cmd.pipelines[p], cmd.overrides, runs_root / names[p],
                                                 cmd.check_input_files);
    if (!first.ok() && !points.empty()) {
      std::vector<std::string> overrides = cmd.overrides;
      for (std::size_t a = 0; a < axes.size(); ++a)
        for (std::size_t k = 0; k < axes[a].keys.size(); ++k)
          if (!is_label(axes[a].keys[k]) && axes[a].keys[k].pipeline.empty())
            overrides.push_back(axes[a].keys[k].key + "=" + points[0].values[a][k]);
      first = validate_file(*registry, global.variables, cmd.pipelines[p], overrides, runs_root / names[p], cmd.check_input_files);
    }
    if (first.ok()) seeds[p] = seed_keys(first.pipeline);
    if (first.ok() && seeds[p].empty() && cmd.repeat > 1)
      std::cerr << "visionpipe: warning: " << cmd.pipelines[p].string()
                << ": no node has an int parameter 'seed'; its " << cmd.repeat << " repeats run the same way\n";
  }

  for (const Axis& axis : axes)
    for (const SweptKey& key : axis.keys)
      if (!key.pipeline.empty() && std::find(names.begin(), names.end(), key.pipeline) == names.end()) {
        std::string known;
        for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
        std::cerr << "sweep: --with '" << key.pipeline << ":" << key.key << "': no pipeline is named '" << key.pipeline
                  << "' (pipelines: " << known << ")\n";
        return kExitUsage;
      }

  // Every run, validated before any starts.
  std::vector<SweepRun> runs;
  std::vector<core::ValidationResult> validations;
  std::size_t invalid = 0;
  for (std::size_t p = 0; p < cmd.pipelines.size(); ++p)
    for (std::size_t i = 0; i < points.size(); ++i)
      for (std::size_t r = 0; r < cmd.repeat; ++r) {
        SweepRun run;
        run.pipeline = p;
        run.point = i;
        run.repeat = r;
        run.overrides = cmd.overrides;
        for (std::size_t a = 0; a < axes.size(); ++a)
          for (std::size_t k = 0; k < axes[a].keys.size(); ++k)
            if (!is_label(axes[a].keys[k]) && (axes[a].keys[k].pipeline.empty() || axes[a].keys[k].pipeline == names[p]))
              run.overrides.push_back(axes[a].keys[k].key + "=" + points[i].values[a][k]);
        if (!seeds[p].empty() && (cmd.seed || cmd.repeat > 1)) {
          run.seed = cmd.seed.value_or(1) + static_cast<std::int64_t>(r);
          for (const std::string& key : seeds[p]) run.overrides.push_back(key + "=" + std::to_string(*run.seed));
        }
        run.run.name = names[p];
        run.run.file = cmd.pipelines[p];
        run.run.run_dir = runs_root / names[p] / ("p" + std::to_string(i) + "-r" + std::to_string(r));
        validations.push_back(
            validate_file(*registry, global.variables, cmd.pipelines[p], run.overrides, run.run.run_dir, cmd.check_input_files));
        const core::ValidationResult& v = validations.back();
        run.valid = v.ok();
        if (v.ok()) {
          for (const core::ResolvedNode& node : v.pipeline.nodes)
            run.run.declared_metrics[node.id] = node.stage->info.contract.metrics;
          run.run.status = RunStatus::kNotRun;
        } else {
          run.run.status = RunStatus::kInvalid;
          run.run.error = core::format_diagnostics(v.diagnostics);
          if (invalid++ < 3)
            std::cerr << run.run.error << cmd.pipelines[p].string() << " at " << point_label(axes, points[i])
                      << ": invalid, not run\n";
        }
        runs.push_back(std::move(run));
      }
  if (invalid > 3) std::cerr << "sweep: ... " << invalid - 3 << " more invalid runs (in sweep.csv)\n";

  std::error_code ec;
  fs::remove_all(runs_root, ec);  // the folder is sweep's own: an earlier sweep's runs must not show up
  fs::create_directories(runs_root, ec);
  if (ec) {
    std::cerr << "visionpipe: error: cannot create report folder '" << runs_root.string() << "': " << ec.message() << "\n";
    return kExitFailure;
  }

  const compare::RunLimits limits{cmd.frames, cmd.threads, cmd.max_in_flight};
  StopOnSignal stop_on_signal;
  std::vector<std::pair<std::size_t, compare::ChildRun>> active;
  std::size_t next = 0, started = 0;
  const std::size_t to_run = runs.size() - invalid;
  std::vector<std::size_t> order(runs.size(), 0);  // a run's place in the order of starts
  const auto describe = [&](const SweepRun& r) {
    std::string text = names[r.pipeline] + " " + point_label(axes, points[r.point]);
    if (cmd.repeat > 1) text += " repeat " + std::to_string(r.repeat);
    return text;
  };
  while (next < runs.size() || !active.empty()) {
    while (!stop_on_signal.requested() && active.size() < cmd.jobs && next < runs.size()) {
      SweepRun& r = runs[next];
      const std::size_t index = next++;
      if (!r.valid) continue;
      fs::create_directories(r.run.run_dir, ec);
      if (ec) {
        r.run.status = RunStatus::kFailed;
        r.run.error = "cannot create '" + r.run.run_dir.string() + "': " + ec.message();
        continue;
      }
      const fs::path result_file =
          cmd.report_dir / (".run-" + std::to_string(::getpid()) + "-" + std::to_string(index) + ".json");
      order[index] = ++started;
      std::cerr << "sweep: [" << started << "/" << to_run << "] running " << describe(r) << "\n";
      // Runs side by side would interleave their log lines: each run's go to its own folder.
      if (auto child = compare::start_child_run(global, limits, *registry, validations[index].pipeline,
                                                stop_on_signal, result_file, r.run, r.run.run_dir / "run.log"))
        active.emplace_back(index, *child);
    }
    if (stop_on_signal.requested()) {
      for (auto& [index, child] : active) compare::interrupt_child_run(child);
      for (; next < runs.size(); ++next)
        if (runs[next].valid) runs[next].run.error = "not run: the sweep was interrupted";
    }
    for (auto it = active.begin(); it != active.end();) {
      SweepRun& r = runs[it->first];
      if (!compare::poll_child_run(it->second, r.run)) {
        ++it;
        continue;
      }
      std::cerr << "sweep: [" << order[it->first] << "/" << to_run << "] " << compare::to_string(r.run.status) << " "
                << describe(r);
      if (r.run.ran()) std::cerr << " (" << compare::fixed_text(r.run.result.wall_ms / 1000.0, 1) << " s)";
      std::cerr << "\n";
      if (r.run.status != RunStatus::kOk && r.run.status != RunStatus::kInterrupted)
        std::cerr << "visionpipe: error: " << r.run.error << " (its log: " << (r.run.run_dir / "run.log").string()
                  << ")\n";
      it = active.erase(it);
    }
    if (!active.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  int status = kExitOk;
  for (const SweepRun& r : runs)
    if (r.run.status != RunStatus::kOk) status = kExitFailure;
  if (stop_on_signal.requested()) status = kExitInterrupted;

  const SweepTables tables = table_columns(runs, cmd.plots);
  {
    // The terminal's view: the first few charted metrics' means per point (everything is in the files).
    constexpr std::size_t kShown = 4;
    std::vector<std::string> header = {"pipeline", "point", "ok"};
    for (std::size_t m = 0; m < std::min(kShown, tables.plotted.size()); ++m) header.push_back(tables.plotted[m]);
    header.emplace_back("wall_ms");
    TextTable table(header);
    for (std::size_t p = 0; p < names.size(); ++p)
      for (std::size_t i = 0; i < points.size(); ++i) {
        const auto repeats = finished_repeats(runs, p, i);
        std::vector<std::string> row = {names[p], point_label(axes, points[i]),
                                        std::to_string(repeats.size()) + "/" + std::to_string(cmd.repeat)};
        for (std::size_t m = 0; m + 3 < header.size(); ++m) {
          const Stats s = point_stats(repeats, header[m + 3]);
          row.push_back(s.n ? compare::metric_text(s.mean) + (s.n > 1 ? " ± " + compare::metric_text(s.stddev) : "") : "-");
        }
        table.add_row(std::move(row));
      }
    table.print(std::cout);
    if (tables.plotted.size() > kShown)
      std::cout << "(" << tables.plotted.size() - kShown << " more charted metrics in summary.csv and index.html)\n";
    std::cout.flush();
  }
  try {
    write_file_atomically(cmd.report_dir / "sweep.csv", sweep_csv(runs, names, axes, points, tables));
    write_file_atomically(cmd.report_dir / "summary.csv", summary_csv(runs, names, axes, points, tables));
    write_file_atomically(cmd.report_dir / "sweep.json",
                          sweep_json(cmd, created, runs, names, axes, points, tables).dump(2) + "\n");
  } catch (const std::exception& e) {
    std::cerr << "visionpipe: error: " << e.what() << "\n";
    return kExitFailure;
  }
  const fs::path scratch = cmd.report_dir / (".charts-" + std::to_string(::getpid()));
  try {
    const auto charts = sweep_charts(runs, names, axes, points, tables, references, cmd.samples.has_value(),
                                     *gnuplot, scratch);
    write_file_atomically(cmd.report_dir / "index.html",
                          sweep_html(cmd, created, runs, names, axes, points, tables, charts));
    // Each chart as a file too, for documents that show one (the README's budget figures).
    fs::remove_all(cmd.report_dir / "charts", ec);
    for (std::size_t k = 0; k < charts.size(); ++k)
      write_file_atomically(cmd.report_dir / "charts" / chart_file_name(k, charts[k].title), charts[k].svg);
    std::cerr << "sweep: report in " << (cmd.report_dir / "index.html").string() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "visionpipe: error: index.html not written: " << e.what() << "\n";
    fs::remove(cmd.report_dir / "index.html", ec);
    status = kExitFailure;
  }
  fs::remove_all(scratch, ec);
  return status;
}

}  // namespace visionpipe::cli
