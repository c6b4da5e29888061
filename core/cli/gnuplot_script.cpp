// The reports' gnuplot charts: see gnuplot_script.hpp.
#include "gnuplot_script.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <system_error>

#include "visionpipe/error.hpp"
#include "visionpipe/io.hpp"

extern char** environ;

namespace visionpipe::cli::compare {

namespace fs = std::filesystem;

namespace {

constexpr const char* kPalette[] = {"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f",
                                    "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};

std::string number(double v) { return std::isfinite(v) ? format_number(v) : "NaN"; }

}  // namespace

const char* palette_colour(std::size_t k) { return kPalette[k % std::size(kPalette)]; }

std::string gnuplot_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += (c == '\n' ? ' ' : c);
  }
  return out + "\"";
}

void GnuplotScript::bars(const std::string& title, const std::string& ylabel, const std::vector<std::string>& rows,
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
    script_ << gnuplot_quoted(rows[r]);
    for (double v : values[r]) script_ << " " << number(v);
    script_ << "\n";
  }
  script_ << "EOD\n";
  begin_chart(title);
  script_ << "set style data histograms\nset style histogram clustered gap 1\n"
          << "set style fill solid 1.0 border rgb \"#333333\"\nset boxwidth 0.9\n"
          << "set yrange [0:*]\nset ylabel " << gnuplot_quoted(ylabel) << "\nunset xlabel\n"
          << (rotate_labels ? "set xtics rotate by -25 nomirror\n" : "set xtics norotate nomirror\n")
          << "plot ";
  for (size_t s = 0; s < series.size(); ++s)
    script_ << (s ? ", '' " : block + " ") << "using " << s + 2 << (s ? "" : ":xtic(1)") << " title "
            << gnuplot_quoted(series[s].first) << " lc rgb " << gnuplot_quoted(series[s].second);
  script_ << "\n";
  end_chart();
}

void GnuplotScript::lines(const std::string& title, const std::string& xlabel, const std::string& ylabel,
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
          << "set xlabel " << gnuplot_quoted(xlabel) << "\nset ylabel " << gnuplot_quoted(ylabel) << "\nplot ";
  for (size_t s = 0; s < points.size(); ++s)
    script_ << (s ? ", " : "") << blocks[s] << " using 1:2 title " << gnuplot_quoted(names[s])
            << " lw 2 pt 7 ps 0.6 lc rgb " << gnuplot_quoted(colours[s]);
  script_ << "\n";
  end_chart();
}

void GnuplotScript::spread_lines(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                                 const std::vector<std::string>& names, const std::vector<std::string>& colours,
                                 const std::vector<std::vector<SpreadPoint>>& points,
                                 const std::vector<std::string>& x_labels, const std::vector<Reference>& references) {
  bool any_value = false;
  for (const auto& series_points : points)
    for (const SpreadPoint& p : series_points) any_value = any_value || std::isfinite(p.mean);
  if (!any_value) return;  // gnuplot refuses a plot with no valid point
  std::vector<std::string> blocks;
  for (size_t s = 0; s < points.size(); ++s) {
    blocks.push_back("$spread" + std::to_string(charts_.size()) + "_" + std::to_string(s));
    script_ << blocks.back() << " << EOD\n";
    for (const SpreadPoint& p : points[s])
      script_ << number(p.x) << " " << number(p.mean) << " " << (std::isfinite(p.spread) ? number(p.spread) : "0")
              << "\n";
    script_ << "EOD\n";
  }
  begin_chart(title);
  script_ << "set yrange [0:*]\nset format x \"%g\"\n";
  if (!x_labels.empty()) {
    script_ << "set xrange [-0.5:" << x_labels.size() - 0.5 << "]\nset xtics (";
    for (size_t k = 0; k < x_labels.size(); ++k)
      script_ << (k ? ", " : "") << gnuplot_quoted(x_labels[k]) << " " << k;
    script_ << ") norotate nomirror\n";
  } else {
    script_ << "set xtics norotate nomirror autofreq\nset offsets graph 0.03, graph 0.03, 0, 0\n";
  }
  script_ << "set xlabel " << gnuplot_quoted(xlabel) << "\nset ylabel " << gnuplot_quoted(ylabel) << "\nplot ";
  for (size_t s = 0; s < points.size(); ++s)
    script_ << (s ? ", " : "") << blocks[s] << " using 1:2:3 with yerrorlines title " << gnuplot_quoted(names[s])
            << " lw 2 pt 7 ps 0.6 lc rgb " << gnuplot_quoted(colours[s]);
  for (const Reference& ref : references)
    script_ << ", " << number(ref.y) << " with lines dt 2 lw 1.5 lc rgb \"#555555\" title "
            << gnuplot_quoted(ref.label);
  script_ << "\n";
  end_chart();
}

std::vector<Chart> GnuplotScript::run(const fs::path& gnuplot) {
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

void GnuplotScript::begin_chart(const std::string& title) {
  const std::string file = "chart" + std::to_string(charts_.size()) + ".svg";
  charts_.push_back({title, file});
  script_ << "reset\n"  // each chart from the same defaults (datablocks stay)
          << "set terminal svg size 900,400 dynamic noenhanced font \"sans,12\" background rgb \"white\"\n"
          << "set datafile missing \"NaN\"\nset key outside right top noenhanced\nset grid ytics\n"
          << "set output " << gnuplot_quoted((dir_ / file).string()) << "\n";
}

}  // namespace visionpipe::cli::compare
