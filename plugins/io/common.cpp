#include "common.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>

#include <visionpipe/common/file_naming.hpp>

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

cv::Mat read_image(const std::string& file, int flags, std::uint64_t frame) {
  cv::Mat mat;
  try {
    mat = cv::imread(file, flags);
  } catch (const cv::Exception& e) {
    VP_THROW("frame " << frame << ": cannot read '" << file << "': " << e.err);
  }
  if (mat.empty()) VP_THROW("frame " << frame << ": '" << file << "' is not a readable image");
  return mat;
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

std::string FilenamePattern::problem(const std::string& pattern) {
  if (std::string problem = common::file_name_pattern_problem(pattern, common::NameFields::kIndexAndCamera);
      !problem.empty())
    return problem;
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
  return common::expand_file_name(pattern, index, camera);
}

}  // namespace visionpipe::io
