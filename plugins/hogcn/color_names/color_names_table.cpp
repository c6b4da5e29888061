// Parsing and validation of the Colour Names table forms described in color_names_table.hpp.
#include "color_names_table.hpp"

#include <visionpipe/error.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>

// share/colornames/derived_w2c.csv, embedded by the assembler (CMake passes its path and rebuilds
// this file when the table changes), so the plugin needs no data file at run time.
#ifndef VISIONPIPE_DERIVED_COLOR_NAMES_CSV
#error "VISIONPIPE_DERIVED_COLOR_NAMES_CSV (the path of derived_w2c.csv) must be defined"
#endif
asm(".pushsection .rodata\n"
    ".global visionpipe_derived_color_names_begin\n"
    ".hidden visionpipe_derived_color_names_begin\n"
    "visionpipe_derived_color_names_begin:\n"
    ".incbin \"" VISIONPIPE_DERIVED_COLOR_NAMES_CSV "\"\n"
    ".global visionpipe_derived_color_names_end\n"
    ".hidden visionpipe_derived_color_names_end\n"
    "visionpipe_derived_color_names_end:\n"
    ".popsection\n");
extern "C" {
__attribute__((visibility("hidden"))) extern const char visionpipe_derived_color_names_begin[];
__attribute__((visibility("hidden"))) extern const char visionpipe_derived_color_names_end[];
}

namespace visionpipe::hogcn {

namespace {

constexpr std::array<std::string_view, kColorNameCount> kLabels = {
    "black", "blue", "brown", "grey", "green", "orange", "pink", "purple", "red", "white", "yellow"};

enum class TableForm { kCsv, kPlain, kRgb };

constexpr int kRgbFormColumns = 3 + kColorNameCount;

const char* form_description(TableForm form) {
  switch (form) {
    case TableForm::kCsv: return "11 comma-separated probabilities";
    case TableForm::kPlain: return "11 whitespace-separated probabilities";
    case TableForm::kRgb: return "14 whitespace-separated numbers (R G B and 11 probabilities)";
  }
  return "";
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

// Splits on commas (csv) or runs of blanks (other forms).
void split_fields(std::string_view line, bool comma_separated, std::vector<std::string_view>& fields) {
  fields.clear();
  if (comma_separated) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    return;
  }
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
}

// The whole field must be a number; from_chars does not accept a leading '+', so skip one.
bool parse_number(std::string_view field, double& value) {
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  if (field.empty()) return false;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  return error == std::errc() && end == field.data() + field.size();
}

struct RgbRow {
  double rgb[3];
  int line;
};

}  // namespace

const std::array<std::string_view, kColorNameCount>& color_name_labels() { return kLabels; }

int color_name_index(std::string_view name) {
  const auto it = std::find(kLabels.begin(), kLabels.end(), name);
  return it == kLabels.end() ? -1 : static_cast<int>(it - kLabels.begin());
}

int ColorNamesTable::top_name_of_row(int index) const {
  const float* p = row(index);
  return static_cast<int>(std::max_element(p, p + kColorNameCount) - p);
}

ColorNamesTable ColorNamesTable::load(const std::filesystem::path& file) {
  std::error_code ec;
  VP_CHECK(std::filesystem::exists(file, ec), "colour-names table '" << file.string() << "': no such file");
  VP_CHECK(std::filesystem::is_regular_file(file, ec),
           "colour-names table '" << file.string() << "': not a regular file");
  std::ifstream in(file, std::ios::binary);
  VP_CHECK(in, "colour-names table '" << file.string() << "': cannot open for reading");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  VP_CHECK(!in.bad(), "colour-names table '" << file.string() << "': read error");
  return parse(text, file.string());
}

ColorNamesTable ColorNamesTable::parse(std::string_view text, const std::string& source_name) {
  ColorNamesTable table;
  table.source_ = source_name;
  table.probabilities_.resize(static_cast<std::size_t>(kColorTableRows) * kColorNameCount);

  bool form_known = false;
  TableForm form = TableForm::kCsv;
  std::vector<RgbRow> rgb_rows;  // rgb form: where each row's bin is, resolved after all lines
  std::vector<std::string_view> fields;
  int rows = 0;
  int line_number = 0;
  std::size_t position = 0;
  while (position < text.size()) {
    std::size_t end = text.find('\n', position);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = trim(text.substr(position, end - position));
    position = end + 1;
    ++line_number;
    if (line.empty() || line.front() == '#' || line.front() == '%') continue;

    if (!form_known) {
      if (line.find(',') != std::string_view::npos) {
        form = TableForm::kCsv;
      } else {
        split_fields(line, false, fields);
        if (fields.size() == static_cast<std::size_t>(kColorNameCount)) {
          form = TableForm::kPlain;
        } else if (fields.size() == static_cast<std::size_t>(kRgbFormColumns)) {
          form = TableForm::kRgb;
        } else {
          VP_THROW(source_name << ':' << line_number << ": expected 11 comma-separated, 11 whitespace-separated "
                               << "or 14 whitespace-separated (R G B p1..p11) numbers, found " << fields.size()
                               << " fields");
        }
      }
      form_known = true;
      if (form == TableForm::kRgb) rgb_rows.reserve(kColorTableRows);
    }
    split_fields(line, form == TableForm::kCsv, fields);
    const std::size_t expected = form == TableForm::kRgb ? kRgbFormColumns : kColorNameCount;
    VP_CHECK(fields.size() == expected, source_name << ':' << line_number << ": expected " << form_description(form)
                                                    << " (the form of the first data line), found " << fields.size()
                                                    << " fields");
    VP_CHECK(rows < kColorTableRows,
             source_name << ':' << line_number << ": more than " << kColorTableRows << " rows");

    double values[kRgbFormColumns];
    for (std::size_t column = 0; column < expected; ++column) {
      VP_CHECK(parse_number(fields[column], values[column]),
               source_name << ':' << line_number << ": column " << column + 1 << ": '" << fields[column]
                           << "' is not a number");
      VP_CHECK(std::isfinite(values[column]), source_name << ':' << line_number << ": column " << column + 1
                                                          << ": '" << fields[column] << "' is not finite");
    }
    const int first_probability = form == TableForm::kRgb ? 3 : 0;
    double sum = 0;
    for (int name = 0; name < kColorNameCount; ++name) {
      const double p = values[first_probability + name];
      VP_CHECK(p >= 0, source_name << ':' << line_number << ": column " << first_probability + name + 1 << " ("
                                   << kLabels[name] << "): probability " << p << " is negative");
      sum += p;
    }
    VP_CHECK(std::abs(sum - 1.0) <= kRowSumTolerance,
             source_name << ':' << line_number << ": probabilities sum to " << sum << ", expected 1 +- "
                         << kRowSumTolerance);
    // csv/plain rows go in file order; rgb rows are placed once all R,G,B are known (below).
    float* out = table.probabilities_.data() + static_cast<std::size_t>(rows) * kColorNameCount;
    for (int name = 0; name < kColorNameCount; ++name) out[name] = static_cast<float>(values[first_probability + name]);
    if (form == TableForm::kRgb) rgb_rows.push_back({{values[0], values[1], values[2]}, line_number});
    ++rows;
  }
  VP_CHECK(form_known, source_name << ':' << line_number << ": no data rows, expected " << kColorTableRows);
  VP_CHECK(rows == kColorTableRows, source_name << ':' << line_number << ": the table ends after " << rows
                                                << " rows, expected " << kColorTableRows);

  if (form == TableForm::kRgb) {
    // 0-based bin indices when nothing exceeds 31, 1-based (MATLAB) when the largest is 32 and the
    // smallest 1, else 8-bit values (any value inside the bin).
    double largest = 0, smallest = 256;
    for (const RgbRow& r : rgb_rows) {
      largest = std::max({largest, r.rgb[0], r.rgb[1], r.rgb[2]});
      smallest = std::min({smallest, r.rgb[0], r.rgb[1], r.rgb[2]});
    }
    const bool one_based = largest == kColorBinsPerChannel && smallest >= 1;
    const bool bin_indices = largest <= kColorBinsPerChannel - 1 || one_based;
    const int first_bin = one_based ? 1 : 0;
    std::vector<float> placed(table.probabilities_.size());
    std::vector<int> placed_from_line(kColorTableRows, 0);
    for (std::size_t k = 0; k < rgb_rows.size(); ++k) {
      const RgbRow& r = rgb_rows[k];
      int bin[3];
      for (int c = 0; c < 3; ++c) {
        const double v = r.rgb[c];
        if (bin_indices) {
          VP_CHECK(v == std::floor(v) && v >= first_bin,
                   source_name << ':' << r.line << ": column " << c + 1 << ": " << v << " is not a bin index "
                               << first_bin << ".." << first_bin + kColorBinsPerChannel - 1);
          bin[c] = static_cast<int>(v) - first_bin;
        } else {
          VP_CHECK(v >= 0 && v < 256, source_name << ':' << r.line << ": column " << c + 1 << ": " << v
                                                  << " is not an 8-bit value 0 <= v < 256");
          bin[c] = static_cast<int>(std::floor(v / 8));
        }
      }
      const int index = bin[0] + kColorBinsPerChannel * bin[1] + kColorBinsPerChannel * kColorBinsPerChannel * bin[2];
      VP_CHECK(placed_from_line[index] == 0,
               source_name << ':' << r.line << ": bin (" << bin[0] << ',' << bin[1] << ',' << bin[2]
                           << ") already given at line " << placed_from_line[index]);
      placed_from_line[index] = r.line;
      std::copy_n(table.probabilities_.data() + k * kColorNameCount, kColorNameCount,
                  placed.data() + static_cast<std::size_t>(index) * kColorNameCount);
    }
    table.probabilities_ = std::move(placed);
  }
  return table;
}

const ColorNamesTable& ColorNamesTable::derived() {
  // A function-local static: parsed once, on first use, thread-safe.
  static const ColorNamesTable table = parse(
      std::string_view(visionpipe_derived_color_names_begin,
                       static_cast<std::size_t>(visionpipe_derived_color_names_end - visionpipe_derived_color_names_begin)),
      "derived:" + std::string(kDerivedColorNamesVersion));
  return table;
}

}  // namespace visionpipe::hogcn
