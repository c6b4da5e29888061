#include "yaml_file.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>

#include <yaml-cpp/eventhandler.h>

#include <visionpipe/error.hpp>

namespace visionpipe::common {
namespace {

namespace fs = std::filesystem;

// Counts nesting over the parser's events and stops before yaml-cpp's node builder would recurse
// deeper than kMaxNesting; notes whether a second document follows.
class DepthGuard final : public YAML::EventHandler {
 public:
  struct TooDeep {
    YAML::Mark mark;
  };
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(mark);
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(mark);
  }
  void OnMapEnd() override { --depth_; }

 private:
  void open(const YAML::Mark& mark) {
    if (++depth_ > YamlFile::kMaxNesting) throw TooDeep{mark};
  }
  size_t depth_ = 0;
};

std::string read_text(const fs::path& path, const std::string& named) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) VP_THROW(named << " does not exist or is not a file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) VP_THROW(named << " cannot be read: " << ec.message());
  if (size == 0) VP_THROW(named << " is empty");
  if (size > YamlFile::kMaxBytes)
    VP_THROW(named << " holds " << size << " bytes; a calibration or rig file is far smaller (at most "
                   << YamlFile::kMaxBytes << ")");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) VP_THROW(named << " cannot be read");
  return text.str();
}

// OpenCV writes "%YAML:1.0" as its first line, which YAML 1.2 parsers refuse: blanked (the line
// stays, so line numbers hold).
void blank_opencv_header(std::string& text) {
  if (text.rfind("%YAML:", 0) != 0) return;
  const size_t end = text.find('\n');
  text.replace(0, end == std::string::npos ? text.size() : end, "");
}

bool is_special_float(const std::string& s, double& value) {
  std::string lower;
  for (char c : s) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == ".nan") value = std::numeric_limits<double>::quiet_NaN();
  else if (lower == ".inf" || lower == "+.inf") value = std::numeric_limits<double>::infinity();
  else if (lower == "-.inf") value = -std::numeric_limits<double>::infinity();
  else return false;
  return true;
}

}  // namespace

YamlFile::YamlFile(const fs::path& path, std::string kind) : path_(path), kind_(std::move(kind)) {
  std::string text = read_text(path, named());
  blank_opencv_header(text);
  std::istringstream events(text);
  YAML::Parser parser(events);
  DepthGuard guard;
  try {
    parser.HandleNextDocument(guard);
    if (parser.HandleNextDocument(guard))
      VP_THROW(named() << " holds a second YAML document; a " << kind_ << " is one document");
  } catch (const DepthGuard::TooDeep& deep) {
    VP_THROW(at(deep.mark) << ": nesting deeper than " << kMaxNesting << " levels; a " << kind_ << " needs a few");
  } catch (const YAML::Exception& e) {
    VP_THROW(at(e.mark) << ": not valid YAML: " << e.msg);
  }
  try {
    root_ = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    VP_THROW(at(e.mark) << ": not valid YAML: " << e.msg);
  }
  if (!root_.IsMap()) VP_THROW(named() << " holds no map of keys at its top level");
}

std::string YamlFile::named() const { return kind_ + " '" + path_.string() + "'"; }

// A key missing from a const map is an invalid node, whose Mark() would throw.
std::string YamlFile::at(const YAML::Node& node) const { return node.IsDefined() ? at(node.Mark()) : named(); }

std::string YamlFile::at(const YAML::Mark& mark) const {
  if (mark.is_null()) return named();
  return named() + ", line " + std::to_string(mark.line + 1);
}

void YamlFile::fail(const YAML::Node& node, const std::string& message) const {
  VP_THROW(at(node) << ": " << message);
}

void YamlFile::fail(const std::string& message) const { VP_THROW(named() << ": " << message); }

void YamlFile::fail_at(const YAML::Mark& mark, const std::string& message) const {
  VP_THROW(at(mark) << ": " << message);
}

YamlFile::Parsed YamlFile::parse_number(const YAML::Node& node, double& value) {
  if (!is_text(node)) return Parsed::kNotANumber;
  if (!is_special_float(node.Scalar(), value) && !YAML::convert<double>::decode(node, value)) return Parsed::kNotANumber;
  return std::isfinite(value) ? Parsed::kFinite : Parsed::kNotFinite;
}

double YamlFile::number(const YAML::Node& node, std::string_view key) const {
  if (!node.IsDefined() || node.IsNull()) fail("has no '" + std::string(key) + "'");
  double value = 0.0;
  switch (parse_number(node, value)) {
    case Parsed::kFinite: break;
    case Parsed::kNotANumber:
      fail(node, "key '" + std::string(key) + "' holds " + (node.IsScalar() ? "'" + node.Scalar() + "'" : "a list or map") +
                     ", which is not a number");
    case Parsed::kNotFinite:
      fail(node, "key '" + std::string(key) + "' holds " + node.Scalar() + "; every value must be finite");
  }
  return value;
}

int YamlFile::whole_number(const YAML::Node& node, std::string_view key, int lo, int hi) const {
  const double value = number(node, key);
  if (value != std::floor(value) || value < lo || value > hi)
    fail(node, "key '" + std::string(key) + "' must be a whole number from " + std::to_string(lo) + " to " +
                   std::to_string(hi) + ", got " + node.Scalar());
  return static_cast<int>(value);
}

std::string YamlFile::text(const YAML::Node& node, std::string_view key) const {
  if (!node.IsDefined() || node.IsNull()) fail("has no '" + std::string(key) + "'");
  if (!node.IsScalar()) fail(node, "key '" + std::string(key) + "' must be a text");
  return node.Scalar();
}

std::vector<double> YamlFile::numbers(const YAML::Node& node, std::string_view key, size_t count) const {
  if (!node.IsDefined() || node.IsNull()) fail("has no '" + std::string(key) + "'");
  if (!is_list(node) || node.size() != count)
    fail(node, "'" + std::string(key) + "' must be a list of " + std::to_string(count) + " numbers");
  std::vector<double> values;
  for (size_t i = 0; i < count; ++i) values.push_back(number(node[i], std::string(key) + "[" + std::to_string(i) + "]"));
  return values;
}

cv::Mat YamlFile::matrix(const YAML::Node& node, std::string_view key, std::string_view what, size_t max_values) const {
  const std::string name = "key '" + std::string(key) + "' (" + std::string(what) + ")";
  auto fill = [&](const YAML::Node& data, int rows, int cols) {
    cv::Mat m(rows, cols, CV_64F);
    for (int i = 0; i < rows * cols; ++i) {
      const YAML::Node value = data[static_cast<size_t>(i)];
      const std::string place = " at row " + std::to_string(i / cols) + ", column " + std::to_string(i % cols);
      // NaN or infinity in a calibration gives images of nothing and distances of nothing, silently.
      switch (parse_number(value, m.at<double>(i / cols, i % cols))) {
        case Parsed::kFinite: break;
        case Parsed::kNotANumber: fail(value, name + " holds something that is not a number" + place);
        case Parsed::kNotFinite: fail(value, name + " holds " + value.Scalar() + place + "; every value must be finite");
      }
    }
    return m;
  };
  if (is_map(node)) {
    const int side = static_cast<int>(std::min<size_t>(max_values, 1u << 20));
    const int rows = whole_number(node["rows"], std::string(key) + ".rows", 1, side);
    const int cols = whole_number(node["cols"], std::string(key) + ".cols", 1, side);
    if (static_cast<size_t>(rows) * static_cast<size_t>(cols) > max_values)
      fail(node, name + " claims " + std::to_string(rows) + "x" + std::to_string(cols) + " values, more than " +
                     std::to_string(max_values));
    if (const YAML::Node dt = node["dt"]; dt.IsDefined()) {
      const std::string type = is_text(dt) ? dt.Scalar() : std::string();
      if (type.size() != 1 || std::string("ucswifdh").find(type[0]) == std::string::npos)
        fail(dt, name + " has element type '" + type + "'; a calibration matrix has one channel of numbers");
    }
    const YAML::Node data = node["data"];
    if (!is_list(data)) fail(node, name + " has no 'data' list");
    if (data.size() != static_cast<size_t>(rows) * static_cast<size_t>(cols))
      fail(data, name + " has " + std::to_string(data.size()) + " values in 'data', but rows x cols is " +
                     std::to_string(rows) + "x" + std::to_string(cols));
    return fill(data, rows, cols);
  }
  if (is_list(node) && node.size() > 0 && is_list(node[0])) {  // a list of rows
    const size_t rows = node.size(), cols = node[0].size();
    if (cols == 0 || rows * cols > max_values) fail(node, name + " is not a matrix of at most " + std::to_string(max_values) + " values");
    cv::Mat m(static_cast<int>(rows), static_cast<int>(cols), CV_64F);
    for (size_t r = 0; r < rows; ++r) {
      const YAML::Node row = node[r];
      if (!is_list(row) || row.size() != cols)
        fail(row, name + ": row " + std::to_string(r) + " does not have " + std::to_string(cols) + " values like row 0");
      fill(row, 1, static_cast<int>(cols)).copyTo(m.row(static_cast<int>(r)));
    }
    return m;
  }
  if (is_list(node)) {
    if (node.size() == 0 || node.size() > max_values) fail(node, name + " is an empty or oversized list");
    return fill(node, 1, static_cast<int>(node.size()));
  }
  fail(node, name + " is not a matrix ({rows, cols, data} or a list of numbers)");
}

}  // namespace visionpipe::common
