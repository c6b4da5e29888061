// Colour Names lookup table (van de Weijer, Schmid, Verbeek, Larlus, "Learning Color Names for
// Real-World Applications", IEEE TIP 18(7), 2009): for each of 32x32x32 RGB bins, the probability of
// each of the 11 basic colour terms. The HOG+CN detector histograms these per cell.
//
// Two sources:
//   ColorNamesTable::load(file)  the published table in one of its usual text forms (below);
//   ColorNamesTable::derived()   the project's own table, derived from the X11 colour names
//                                (share/colornames/README.md), embedded in the binary.
//
// Accepted file forms (detected from the first data line; every data line must have the same form):
//   csv        11 comma-separated probabilities per line (w2c.csv);
//   plain      11 whitespace-separated probabilities per line;
//   rgb        14 whitespace-separated numbers "R G B p1 ... p11" (the w2c.txt text distribution);
//              R,G,B are 0-based bin indices when no value in the file exceeds 31, 1-based (MATLAB)
//              indices when the largest is 32 and the smallest 1, otherwise 8-bit values (bin lower
//              edge, bin centre or any value inside the bin, 0 <= v < 256) and the bin is floor(v/8).
//              Lines may come in any order; every bin must appear exactly once.
// In the csv and plain forms, line k (0-based, counting data lines) is row k, with
//   row = R/8 + 32*(G/8) + 1024*(B/8)   (R fastest, integer division, as MATLAB's im2c.m).
// Blank lines and lines whose first non-blank character is '#' or '%' are ignored.
// Validation: exactly 32768 rows, 11 finite, non-negative probabilities per row, each row summing to
// 1 within kRowSumTolerance. Every error is a visionpipe::Error naming file:line.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace visionpipe::hogcn {

// black, blue, brown, grey, green, orange, pink, purple, red, white, yellow (the column order of
// the published table).
inline constexpr int kColorNameCount = 11;
inline constexpr int kColorBinsPerChannel = 32;
inline constexpr int kColorTableRows = kColorBinsPerChannel * kColorBinsPerChannel * kColorBinsPerChannel;
// Row sums must lie in [1 - tol, 1 + tol]. The published table's sums are within 2e-7 of 1 as
// float32; a table printed with 4 decimals can be off by up to 11 * 5e-5 = 5.5e-4; 1e-3 accepts both
// and still rejects a row that is not a distribution.
inline constexpr double kRowSumTolerance = 1e-3;

// Version of the derivation method behind ColorNamesTable::derived(); source() is "derived:" + it.
inline constexpr std::string_view kDerivedColorNamesVersion = "x11-lab-kde-1";

const std::array<std::string_view, kColorNameCount>& color_name_labels();

// Index of a name in color_name_labels(), or -1.
int color_name_index(std::string_view name);

// Row of the table for an 8-bit pixel.
constexpr int color_table_row(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return (r >> 3) + kColorBinsPerChannel * (g >> 3) + kColorBinsPerChannel * kColorBinsPerChannel * (b >> 3);
}

class ColorNamesTable {
 public:
  // Reads a published form (see above); throws visionpipe::Error naming file:line.
  static ColorNamesTable load(const std::filesystem::path& file);
  // Parses table text already in memory; `source_name` names it in errors and in source().
  static ColorNamesTable parse(std::string_view text, const std::string& source_name);
  // The project's own table (share/colornames/derived_w2c.csv), embedded at build time; parsed once
  // on first use (thread-safe).
  static const ColorNamesTable& derived();

  // 11 probabilities for an 8-bit pixel, in the order of color_name_labels().
  const float* probabilities(std::uint8_t r, std::uint8_t g, std::uint8_t b) const {
    return row(color_table_row(r, g, b));
  }
  const float* row(int index) const { return probabilities_.data() + static_cast<std::size_t>(index) * kColorNameCount; }
  // Index of the most probable name (the first one on ties).
  int top_name(std::uint8_t r, std::uint8_t g, std::uint8_t b) const { return top_name_of_row(color_table_row(r, g, b)); }
  int top_name_of_row(int index) const;
  // The file path, or "derived:<version>" for the embedded table.
  const std::string& source() const { return source_; }

 private:
  ColorNamesTable() = default;
  std::vector<float> probabilities_;  // kColorTableRows x kColorNameCount, row-major
  std::string source_;
};

}  // namespace visionpipe::hogcn
