#include "common.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>

namespace visionpipe::io {

ValueCheck positive() {
  return {"> 0", [](const ParamValue& v) -> std::string {
            double x = 1.0;
            if (auto* d = std::get_if<double>(&v)) x = *d;
            if (auto* i = std::get_if<std::int64_t>(&v)) x = static_cast<double>(*i);
            if (!(x > 0.0)) return "must be greater than 0, got " + format_value(v);
            return {};
          }};
}

int imread_flags(const std::string& color) {
  if (color == "gray") return cv::IMREAD_GRAYSCALE;
  if (color == "unchanged") return cv::IMREAD_UNCHANGED;
  return cv::IMREAD_COLOR;
}

namespace {
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
}  // namespace

bool natural_less(std::string_view a, std::string_view b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (is_digit(a[i]) && is_digit(b[j])) {
      // Compare the digit runs by value without converting (runs may exceed 64 bits).
      size_t ia = i, jb = j;
      while (ia < a.size() && a[ia] == '0') ++ia;
      while (jb < b.size() && b[jb] == '0') ++jb;
      size_t ea = ia, eb = jb;
      while (ea < a.size() && is_digit(a[ea])) ++ea;
      while (eb < b.size() && is_digit(b[eb])) ++eb;
      const std::string_view run_a = a.substr(ia, ea - ia), run_b = b.substr(jb, eb - jb);
      if (run_a.size() != run_b.size()) return run_a.size() < run_b.size();
      if (run_a != run_b) return run_a < run_b;
      i = ea;
      j = eb;
    } else {
      if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
      ++i;
      ++j;
    }
  }
  if ((a.size() - i) != (b.size() - j)) return (a.size() - i) < (b.size() - j);
  return a < b;  // equal in natural order ("1" vs "01"): keep a total order
}

void natural_sort(std::vector<std::string>& paths) {
  std::sort(paths.begin(), paths.end(),
            [](const std::string& a, const std::string& b) { return natural_less(a, b); });
}

namespace {

// One "{...}" field of a file-name pattern.
struct Field {
  std::string name;  // "index" or "camera"
  int width = 0;     // zero-padded width for {index:0N}
};

// Parses the field starting at pattern[open] == '{'; sets `end` to the index after '}'.
std::string parse_field(const std::string& pattern, size_t open, Field& field, size_t& end) {
  const size_t close = pattern.find('}', open);
  if (close == std::string::npos) return "unclosed '{' at position " + std::to_string(open);
  const std::string body = pattern.substr(open + 1, close - open - 1);
  end = close + 1;
  const size_t colon = body.find(':');
  field.name = body.substr(0, colon);
  if (field.name != "index" && field.name != "camera")
    return "unknown field '{" + body + "}' (known: {index}, {index:06}, {camera})";
  if (colon != std::string::npos) {
    const std::string spec = body.substr(colon + 1);
    if (field.name != "index" || spec.size() < 2 || spec.size() > 3 || spec[0] != '0' ||
        !std::all_of(spec.begin(), spec.end(), is_digit))
      return "bad field '{" + body + "}': only {index:0N} with N in 1..20 is supported";
    field.width = std::stoi(spec.substr(1));
    if (field.width < 1 || field.width > 20)
      return "bad field '{" + body + "}': width must be 1..20";
  }
  return {};
}

}  // namespace

std::string FilenamePattern::problem(const std::string& pattern) {
  if (pattern.empty()) return "must not be empty";
  if (pattern.find('/') != std::string::npos)
    return "must be a file name without '/', got '" + pattern + "' (use `directory` for folders)";
  bool has_index = false;
  for (size_t i = 0; i < pattern.size();) {
    if (pattern[i] == '}') return "unmatched '}' at position " + std::to_string(i);
    if (pattern[i] != '{') { ++i; continue; }
    Field field;
    size_t end = 0;
    if (auto p = parse_field(pattern, i, field, end); !p.empty()) return p;
    has_index = has_index || field.name == "index";
    i = end;
  }
  // Without the index every frame would overwrite the same file.
  if (!has_index) return "must contain {index} (or {index:06}), got '" + pattern + "'";
  const auto dot = pattern.rfind('.');
  if (dot == std::string::npos || dot + 1 == pattern.size())
    return "needs an image extension such as .png or .jpg, got '" + pattern + "'";
  const std::string extension = pattern.substr(dot);
  if (extension.find('{') != std::string::npos || !cv::haveImageWriter("x" + extension))
    return "OpenCV cannot write '" + extension + "' files (try .png, .jpg, .bmp, .tif)";
  return {};
}

std::string FilenamePattern::expand(const std::string& pattern, std::uint64_t index,
                                    const std::string& camera) {
  std::string out;
  for (size_t i = 0; i < pattern.size();) {
    if (pattern[i] != '{') { out += pattern[i++]; continue; }
    Field field;
    size_t end = 0;
    if (auto p = parse_field(pattern, i, field, end); !p.empty()) VP_THROW("file name pattern '" << pattern << "': " << p);
    if (field.name == "camera") {
      out += camera;
    } else {
      std::string digits = std::to_string(index);
      if (static_cast<int>(digits.size()) < field.width)
        digits.insert(0, static_cast<size_t>(field.width) - digits.size(), '0');
      out += digits;
    }
    i = end;
  }
  return out;
}

}  // namespace visionpipe::io
