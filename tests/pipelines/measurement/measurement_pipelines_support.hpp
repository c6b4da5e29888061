// What the measurement pipeline tests share: the plugin registry, validating and running a
// pipeline of pipelines/measurement with the shared data folder as ${data}, and the check of the
// images a run saved. Header-only (inline), for measurement_pipelines_test.cpp and
// measurement_hard_pair_test.cpp.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "../../plugins/stage_test_support.hpp"
#include "../../plugins/stereo/stereo_test_data.hpp"
#include "visionpipe/core/executor.hpp"
#include "visionpipe/core/validate.hpp"

namespace vp_measurement_test {

using namespace vp_test;
using vp_stereo_test::shared_data_dir;
namespace core = visionpipe::core;
using Metrics = std::map<std::string, double>;

inline const fs::path kDir = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines/measurement";

inline const core::Registry& registry() {
  static const core::Registry& r = []() -> const core::Registry& {
    static core::Registry reg;
    reg.load_directory(VISIONPIPE_PLUGIN_DIR);
    return reg;
  }();
  return r;
}

inline bool has_stage(const std::string& name) { return registry().find_stage(name) != nullptr; }

// The Middlebury pipelines reach the shared data through ${data}.
inline core::Variables data_variable() {
  if (shared_data_dir().empty()) return {};
  return {{"data", shared_data_dir().string()}};
}

inline core::ValidationResult validate(const std::string& name, const fs::path& output_dir,
                                std::vector<std::string> overrides = {}) {
  return core::validate_pipeline(core::load_pipeline(kDir / name, overrides, data_variable()), registry(), {output_dir});
}

// Runs one pipeline into `dir` (with --set style `overrides`); its metrics by node.
inline std::map<std::string, Metrics> run(const std::string& name, const fs::path& dir,
                                   std::vector<std::string> overrides = {}) {
  const auto v = validate(name, dir, std::move(overrides));
  EXPECT_TRUE(v.ok()) << name << ":\n" << core::format_diagnostics(v.diagnostics);
  if (!v.ok()) return {};
  core::RunOptions options;
  options.output_dir = dir;
  options.threads = 2;
  const auto result = core::run_pipeline(v.pipeline, registry(), options);
  EXPECT_TRUE(result.ok) << name << ": " << (result.failure ? result.failure->str() : "");
  return result.metrics;
}

// The three PNGs of frame 0 exist, have `size`, and the error image uses only its four colours.
inline void expect_images(const fs::path& dir, cv::Size size) {
  for (const char* file : {"disparity/disparity_000000.png", "disparity/ground_truth_000000.png",
                           "disparity/error_000000.png", "disparity/disparity_000000.pfm"}) {
    SCOPED_TRACE(file);
    ASSERT_TRUE(fs::exists(dir / file));
    if (fs::path(file).extension() != ".png") continue;
    const cv::Mat img = cv::imread((dir / file).string(), cv::IMREAD_COLOR);
    EXPECT_EQ(img.size(), size);
  }
  const cv::Mat error = cv::imread((dir / "disparity/error_000000.png").string(), cv::IMREAD_COLOR);
  std::map<std::string, int> colours;
  for (int y = 0; y < error.rows; ++y)
    for (int x = 0; x < error.cols; ++x) {
      const cv::Vec3b c = error.at<cv::Vec3b>(y, x);
      const std::string name = c == cv::Vec3b(0, 0, 0)         ? "black"
                               : c == cv::Vec3b(0, 0, 255)     ? "red"
                               : c == cv::Vec3b(0, 255, 255)   ? "yellow"
                               : c == cv::Vec3b(128, 128, 128) ? "grey"
                                                               : "other";
      ++colours[name];
    }
  EXPECT_EQ(colours.count("other"), 0u);
  EXPECT_GT(colours["black"], error.rows * error.cols / 2) << "most pixels are right";
  EXPECT_GT(colours["red"] + colours["yellow"], 0);
}

}  // namespace vp_measurement_test
