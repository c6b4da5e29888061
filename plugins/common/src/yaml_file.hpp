// A small YAML file read with yaml-cpp for one purpose (a calibration file, a camera's sensor.yaml,
// a rig), with the file, line and key in every error. Internal to plugin_common.
//
// Why not cv::FileStorage: OpenCV 4.6's YAML parser never returns from some malformed files (two
// found by fuzzing), and its errors name neither line nor key. yaml-cpp reads OpenCV's own YAML
// too: its "%YAML:1.0" first line (not a YAML 1.2 directive) is blanked before parsing, and
// `!!opencv-matrix` maps {rows, cols, dt, data} are read like ROS's and EuRoC's {rows, cols, data}.
// Guards: at most kMaxBytes, nesting at most kMaxNesting (yaml-cpp recurses per level), one
// document per file (a second one is an error, not silently dropped).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>
#include <yaml-cpp/yaml.h>

namespace visionpipe::common {

// Type tests that are false for a key missing from a const map (yaml-cpp's IsMap() etc. throw there).
inline bool is_map(const YAML::Node& n) { return n.IsDefined() && n.IsMap(); }
inline bool is_list(const YAML::Node& n) { return n.IsDefined() && n.IsSequence(); }
inline bool is_text(const YAML::Node& n) { return n.IsDefined() && n.IsScalar(); }

class YamlFile {
 public:
  static constexpr std::uintmax_t kMaxBytes = 64u << 20;
  static constexpr size_t kMaxNesting = 32;

  // Reads and parses `path`; `kind` names it in messages ("calibration file"). Throws
  // visionpipe::Error for a missing, empty, oversized, unparsable or non-map file.
  YamlFile(const std::filesystem::path& path, std::string kind);

  const YAML::Node& root() const { return root_; }
  const std::filesystem::path& path() const { return path_; }

  // "calibration file 'f.yaml'" and "calibration file 'f.yaml', line 3".
  std::string named() const;
  std::string at(const YAML::Node& node) const;
  std::string at(const YAML::Mark& mark) const;
  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const;
  [[noreturn]] void fail(const std::string& message) const;
  [[noreturn]] void fail_at(const YAML::Mark& mark, const std::string& message) const;

  // f(), with a yaml-cpp exception from reading this file's nodes (a key looked up in a scalar, a
  // conversion) turned into visionpipe::Error at its line.
  template <class F>
  auto guarded(F&& f) const -> decltype(f()) {
    try {
      return f();
    } catch (const YAML::Exception& e) {
      fail_at(e.mark, e.msg);
    }
  }

  // `key` (a dotted path such as "cam1.intrinsics") names the value in messages.
  double number(const YAML::Node& node, std::string_view key) const;  // finite
  int whole_number(const YAML::Node& node, std::string_view key, int lo, int hi) const;
  std::string text(const YAML::Node& node, std::string_view key) const;
  std::vector<double> numbers(const YAML::Node& node, std::string_view key, size_t count) const;  // a list

  // A matrix of finite numbers as CV_64F: a map {rows, cols, data} (OpenCV, ROS, EuRoC; `dt` must be
  // one channel when given), a list of lists (Kalibr), or a flat list (1xN). At most max_values.
  cv::Mat matrix(const YAML::Node& node, std::string_view key, std::string_view what, size_t max_values = 4096) const;

 private:
  enum class Parsed { kFinite, kNotFinite, kNotANumber };
  static Parsed parse_number(const YAML::Node& node, double& value);

  std::filesystem::path path_;
  std::string kind_;
  YAML::Node root_;
};

}  // namespace visionpipe::common
