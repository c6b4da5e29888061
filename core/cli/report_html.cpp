// `visionpipe compare`: index.html, one self-contained page (images and charts as data: URIs, no
// script, no external file), viewable offline.
//
// Order: what was compared (the input check, failures), the summary table, the images of every run
// side by side, the charts, then the per-stage and per-metric tables.
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <system_error>

#include "compare.hpp"
#include "visionpipe/error.hpp"
#include "visionpipe/io.hpp"

namespace visionpipe::cli::compare {

namespace fs = std::filesystem;

std::string html_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) | static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0u);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += two ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

namespace {

std::string escape(const std::string& s) { return html_escape(s); }

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) VP_THROW("cannot read '" << file.string() << "'");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// "image/png", "image/jpeg", or "" for files the page does not show.
std::string image_mime(const fs::path& file) {
  const std::string ext = lower(file.extension().string());
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  return "";
}


// One row of the image grid: a relative path and, per run, its file (empty when that run has none).
struct ImageRow {
  std::string relative;
  std::vector<fs::path> files;  // parallel to CompareReport::runs
  bool identical = false;       // the same bytes in every run that ran: shown once
};

struct ImageGrid {
  std::vector<ImageRow> rows;
  std::map<std::string, std::size_t> omitted;  // folder -> rows not shown
};

ImageGrid collect_images(const CompareReport& report, std::size_t per_folder) {
  std::map<std::string, std::vector<fs::path>> by_relative;
  for (size_t k = 0; k < report.runs.size(); ++k) {
    const ComparedRun& run = report.runs[k];
    std::error_code ec;
    if (!run.ran() || !fs::is_directory(run.run_dir, ec)) continue;
    for (auto it = fs::recursive_directory_iterator(run.run_dir, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      if (!it->is_regular_file(ec) || image_mime(it->path()).empty()) continue;
      const std::string relative = it->path().lexically_relative(run.run_dir).generic_string();
      auto& files = by_relative[relative];
      files.resize(report.runs.size());
      files[k] = it->path();
    }
  }
  ImageGrid grid;
  std::map<std::string, std::size_t> shown;  // folder -> rows shown
  for (auto& [relative, files] : by_relative) {  // sorted: frame 0 before frame 1
    const std::string folder = fs::path(relative).parent_path().generic_string();
    if (shown[folder] >= per_folder) {
      ++grid.omitted[folder];
      continue;
    }
    ++shown[folder];
    ImageRow row{relative, files, false};
    // Identical in every run that ran (e.g. the ground truth, the input): shown once.
    std::optional<std::string> first;
    bool identical = true;
    std::size_t runs_that_ran = 0;
    for (size_t k = 0; k < report.runs.size() && identical; ++k) {
      if (!report.runs[k].ran()) continue;
      ++runs_that_ran;
      if (files[k].empty()) {
        identical = false;
        break;
      }
      std::error_code ec;
      const auto size = fs::file_size(files[k], ec);
      if (ec) {
        identical = false;
        break;
      }
      if (!first) {
        first = read_bytes(files[k]);
      } else if (size != first->size() || read_bytes(files[k]) != *first) {
        identical = false;
      }
    }
    row.identical = identical && runs_that_ran > 1;
    grid.rows.push_back(std::move(row));
  }
  return grid;
}

std::string img_tag(const fs::path& file, const std::string& alt) {
  return "<img src=\"data:" + image_mime(file) + ";base64," + base64(read_bytes(file)) + "\" alt=\"" +
         escape(alt) + "\">";
}

}  // namespace

const char* const kReportStyle = R"(
body { font-family: sans-serif; margin: 1.5em; color: #222; background: #fff; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; }
h2 { font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.5em 0; }
th, td { border: 1px solid #ccc; padding: 2px 8px; text-align: right; font-size: 0.9em; }
th { background: #f0f0f0; }
td.text, th.text { text-align: left; }
tr.failed td { background: #fde2e2; }
.note { color: #555; font-size: 0.9em; }
.warning { background: #fff3cd; border: 1px solid #e0c060; padding: 0.5em; }
.error { background: #fde2e2; border: 1px solid #d08080; padding: 0.5em; white-space: pre-wrap; font-family: monospace; font-size: 0.85em; }
.images { display: flex; flex-wrap: wrap; gap: 12px; align-items: flex-start; margin-bottom: 1em; }
.images figure { margin: 0; }
.images img { max-width: 400px; min-width: 160px; image-rendering: pixelated; border: 1px solid #ccc; }
figcaption { font-size: 0.85em; color: #444; }
.chart img { width: 900px; max-width: 100%; }
.swatch { display: inline-block; width: 0.9em; height: 0.9em; vertical-align: middle; margin-right: 4px; }
)";

std::string build_html_report(const CompareReport& report, const HtmlOptions& options) {
  const std::vector<Chart> charts = render_charts(report, options);
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<title>visionpipe compare</title>\n<style>" << kReportStyle << "</style>\n</head>\n<body>\n";
  h << "<h1>visionpipe compare</h1>\n<p class=\"note\">" << escape(report.created_utc) << "; "
    << report.runs.size() << " pipelines; frames: "
    << (report.frames_limit ? "at most " + std::to_string(*report.frames_limit) : std::string("every frame"));
  if (!report.overrides.empty()) {
    h << "; overrides applied to every pipeline:";
    for (const std::string& o : report.overrides) h << " <code>--set " << escape(o) << "</code>";
  }
  h << "</p>\n";

  // What was compared.
  h << "<p class=\"" << (report.inputs.same ? "note" : "warning") << "\">" << escape(report.inputs.message)
    << "</p>\n";
  if (!report.inputs.sources.empty()) {
    h << "<details><summary class=\"note\">Input sources</summary><ul>";
    for (const std::string& s : report.inputs.sources) h << "<li><code>" << escape(s) << "</code></li>";
    h << "</ul></details>\n";
  }
  for (const ComparedRun& run : report.runs)
    if (run.status != RunStatus::kOk)
      h << "<p><b>" << escape(run.name) << "</b> (" << escape(run.file.string()) << "): "
        << to_string(run.status) << "</p><div class=\"error\">" << escape(run.error) << "</div>\n";

  // Summary table.
  h << "<h2>Summary</h2>\n<table>\n<tr><th class=\"text\">pipeline</th><th class=\"text\">status</th>"
    << "<th>frames</th><th>frame median ms</th><th>frame p95 ms</th><th>latency median ms</th>"
    << "<th>latency p95 ms</th><th>frames/s</th><th class=\"text\">file</th></tr>\n";
  for (const ComparedRun& run : report.runs) {
    h << "<tr" << (run.status == RunStatus::kOk ? "" : " class=\"failed\"") << "><td class=\"text\">"
      << escape(run.name) << "</td><td class=\"text\">" << to_string(run.status) << "</td>";
    if (run.ran()) {
      const FrameTimes& t = run.frame_times;
      const double fps = run.result.wall_ms > 0 ? static_cast<double>(run.result.frames) * 1000 / run.result.wall_ms : 0;
      h << "<td>" << run.result.frames << "</td><td>" << fixed_text(t.compute.median_ms) << "</td><td>"
        << fixed_text(t.compute.p95_ms) << "</td><td>" << fixed_text(t.latency.median_ms) << "</td><td>"
        << fixed_text(t.latency.p95_ms) << "</td><td>" << fixed_text(fps, 1) << "</td>";
    } else {
      h << "<td colspan=\"6\"></td>";
    }
    h << "<td class=\"text\">" << escape(run.file.string()) << "</td></tr>\n";
  }
  std::size_t fewest_frames = SIZE_MAX;
  for (const ComparedRun& run : report.runs)
    if (run.ran()) fewest_frames = std::min(fewest_frames, run.frame_times.compute.samples);
  h << "</table>\n";
  if (fewest_frames < 5)
    h << "<p class=\"warning\">Some run timed fewer than 5 frames: its median and p95 include "
         "first-call costs (allocations, encoder set-up) and say little about steady speed. Give it more "
         "frames (e.g. the same image listed several times) for a steady figure.</p>\n";
  h << "<p class=\"note\">frame: the sum of the stages' process() times for one frame; latency: "
       "from the frame's first stage call starting to its last ending (stages of consecutive frames "
       "overlap, so frames/s can exceed 1000 / latency). Both from each run's trace.json.</p>\n";

  // Images, side by side.
  const ImageGrid grid = collect_images(report, options.images_per_folder);
  h << "<h2>Images</h2>\n";
  if (grid.rows.empty()) h << "<p class=\"note\">No run wrote a PNG or JPEG image into its folder.</p>\n";
  for (const ImageRow& row : grid.rows) {
    h << "<h3><code>" << escape(row.relative) << "</code>"
      << (row.identical ? " <span class=\"note\">(identical in every run)</span>" : "") << "</h3>\n"
      << "<div class=\"images\">";
    for (size_t k = 0; k < report.runs.size(); ++k) {
      if (!report.runs[k].ran()) continue;
      h << "<figure>";
      if (row.files[k].empty())
        h << "<div class=\"note\">(none)</div>";
      else
        h << img_tag(row.files[k], report.runs[k].name + ": " + row.relative);
      h << "<figcaption>" << escape(row.identical ? std::string("every run") : report.runs[k].name)
        << "</figcaption></figure>";
      if (row.identical) break;
    }
    h << "</div>\n";
  }
  for (const auto& [folder, count] : grid.omitted)
    h << "<p class=\"note\">" << count << " more images in <code>" << escape(folder.empty() ? "." : folder)
      << "/</code> not shown (at most " << options.images_per_folder << " per folder).</p>\n";

  // Charts.
  h << "<h2>Charts</h2>\n";
  if (charts.empty()) h << "<p class=\"note\">No pipeline ran: nothing to chart.</p>\n";
  for (const Chart& chart : charts)
    h << "<figure class=\"chart\"><figcaption>" << escape(chart.title) << "</figcaption><img src=\"data:image/svg+xml;base64,"
      << base64(chart.svg) << "\" alt=\"" << escape(chart.title) << "\"></figure>\n";

  // Per stage.
  h << "<h2>Stages</h2>\n<table>\n<tr><th class=\"text\">pipeline</th><th class=\"text\">node</th>"
       "<th class=\"text\">stage</th><th>frames</th><th>mean ms</th><th>p50 ms</th><th>p95 ms</th>"
       "<th>max ms</th><th>total ms</th></tr>\n";
  for (const ComparedRun& run : report.runs)
    for (const core::StageTiming& t : run.result.timing)
      h << "<tr><td class=\"text\">" << escape(run.name) << "</td><td class=\"text\">" << escape(t.node_id)
        << "</td><td class=\"text\">" << escape(t.stage) << "</td><td>" << t.frames << "</td><td>"
        << fixed_text(t.mean_ms) << "</td><td>" << fixed_text(t.p50_ms) << "</td><td>" << fixed_text(t.p95_ms) << "</td><td>"
        << fixed_text(t.max_ms) << "</td><td>" << fixed_text(t.total_ms) << "</td></tr>\n";
  h << "</table>\n";

  // Metrics, one column per pipeline.
  std::set<std::string> names;
  std::vector<std::map<std::string, double>> flat;
  for (const ComparedRun& run : report.runs) {
    flat.push_back(flat_metrics(run));
    for (const auto& [name, value] : flat.back()) {
      const auto declared = declared_metric(run, name);
      if (!declared || !is_per_frame_metric(*declared)) names.insert(name);
    }
  }
  h << "<h2>Metrics</h2>\n<table>\n<tr><th class=\"text\">node.metric</th><th class=\"text\">unit</th>"
       "<th class=\"text\">better</th>";
  for (const ComparedRun& run : report.runs) h << "<th>" << escape(run.name) << "</th>";
  h << "</tr>\n";
  for (const std::string& name : names) {
    const auto declared = declared_metric(report, name);
    h << "<tr><td class=\"text\">" << escape(name) << "</td><td class=\"text\">"
      << escape(declared ? declared->spec->unit : "") << "</td><td class=\"text\">"
      << escape(declared ? goal_text(declared->spec->goal) : "") << "</td>";
    for (const auto& values : flat) {
      const auto it = values.find(name);
      h << "<td>" << (it == values.end() ? "-" : metric_text(it->second)) << "</td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n<p class=\"note\">Every run's own files (metrics.json, timing.json, trace.json, what "
       "its stages wrote) are in <code>runs/&lt;pipeline&gt;/</code>; the numbers above are also in "
       "summary.csv and summary.json.</p>\n</body>\n</html>\n";
  return h.str();
}

}  // namespace visionpipe::cli::compare
