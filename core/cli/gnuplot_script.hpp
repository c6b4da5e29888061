// One gnuplot script that draws several SVG charts (data as inline datablocks), for the reports of
// `compare` and `sweep`: charts are added one by one, then run() starts gnuplot once, reads the
// SVGs back and returns them in order. The scratch folder is the caller's to create and remove.
#pragma once

#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "compare.hpp"

namespace visionpipe::cli::compare {

// Tableau 10: distinct on screen and in print; series k gets palette_colour(k) in every chart.
const char* palette_colour(std::size_t k);

class GnuplotScript {
 public:
  explicit GnuplotScript(std::filesystem::path dir) : dir_(std::move(dir)) {}

  // A clustered bar chart: one cluster per row label, one bar per series (name, colour).
  void bars(const std::string& title, const std::string& ylabel, const std::vector<std::string>& rows,
            const std::vector<std::pair<std::string, std::string>>& series,
            const std::vector<std::vector<double>>& values,  // [row][series]
            bool rotate_labels);

  // Lines: one (x, y) series each.
  void lines(const std::string& title, const std::string& xlabel, const std::string& ylabel,
             const std::vector<std::string>& names, const std::vector<std::string>& colours,
             const std::vector<std::vector<std::pair<double, double>>>& points);

  // A point of a line with its spread: the mean over repeats and the standard deviation (0 or NaN
  // for one sample: no bar).
  struct SpreadPoint {
    double x = 0, mean = 0, spread = 0;
  };
  // A horizontal reference line (e.g. a paper's figure) drawn across the chart.
  struct Reference {
    double y = 0;
    std::string label;
  };
  // Lines with error bars. `x_labels`, when not empty, names the x positions 0, 1, ... (values
  // that are not numbers); otherwise x is numeric.
  void spread_lines(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                    const std::vector<std::string>& names, const std::vector<std::string>& colours,
                    const std::vector<std::vector<SpreadPoint>>& points,
                    const std::vector<std::string>& x_labels, const std::vector<Reference>& references);

  bool empty() const { return charts_.empty(); }

  // Runs gnuplot on the script (in dir/charts.gp, its output in dir/gnuplot.log). Throws
  // visionpipe::Error when gnuplot cannot start, fails, or writes no SVG.
  std::vector<Chart> run(const std::filesystem::path& gnuplot);

 private:
  void begin_chart(const std::string& title);
  void end_chart() { script_ << "unset output\n"; }

  std::filesystem::path dir_;
  std::ostringstream script_;
  std::vector<Chart> charts_;
};

// A text as a gnuplot string literal.
std::string gnuplot_quoted(const std::string& s);

}  // namespace visionpipe::cli::compare
