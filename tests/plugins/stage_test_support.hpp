// Helpers for the stage tests of tests/plugins/*: a scratch folder per test and a harness built
// on the build tree's plugin folder only (so a stale installed plugin can never be picked up).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <visionpipe/error.hpp>
#include <visionpipe/testing/harness.hpp>

namespace vp_test {

namespace fs = std::filesystem;

// A fresh, empty folder for the running test, removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : name)
      if (c == '/') c = '_';
    path_ = fs::temp_directory_path() / ("vp-stage-test-" + std::to_string(::getpid())) / name;
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

inline visionpipe::testing::HarnessOptions options_in(const fs::path& dir) {
  visionpipe::testing::HarnessOptions o;
  o.plugin_dirs = {VISIONPIPE_PLUGIN_DIR};
  o.base_dir = dir;
  o.output_dir = dir;
  return o;
}

inline visionpipe::testing::StageHarness make_stage(const std::string& yaml, const fs::path& dir) {
  return visionpipe::testing::StageHarness::from_yaml(yaml, options_in(dir));
}

// The message of the visionpipe::Error that `f` throws; fails the test when it throws nothing.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const visionpipe::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a visionpipe::Error, nothing was thrown";
  return {};
}

inline void write_text(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

inline std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Names of the entries of `dir`, sorted (hidden temporary files included: none may be left).
inline std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  if (!fs::exists(dir)) return names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace vp_test
