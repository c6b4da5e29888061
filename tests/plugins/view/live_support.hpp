// Shared by the live view's pipeline tests: a scratch folder with a pipeline over solid-colour
// frames, visionpipe run in the background, and colour counting on screenshots.
#pragma once

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../../core/cli/process.hpp"

namespace view_test {

namespace fs = std::filesystem;
using visionpipe::cli_test::ProcessResult;

// Frame k's colour (BGR): none is grey, black or white, so no label, bar or background has it.
inline const std::vector<cv::Vec3b> kFrameColours = {{255, 0, 255}, {255, 255, 0}, {0, 200, 255}};
inline constexpr int kFrameWidth = 240, kFrameHeight = 180;

inline fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("vp-view-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// frame0.png ... one solid colour each, and pipeline.yaml: io.image_sequence -> node `view` of
// `stage` with `params` (a YAML flow mapping).
inline fs::path write_pipeline(const fs::path& dir, const std::string& stage, const std::string& params) {
  for (size_t k = 0; k < kFrameColours.size(); ++k) {
    const cv::Vec3b c = kFrameColours[k];
    cv::imwrite((dir / ("frame" + std::to_string(k) + ".png")).string(),
                cv::Mat(kFrameHeight, kFrameWidth, CV_8UC3, cv::Scalar(c[0], c[1], c[2])));
  }
  const fs::path pipeline = dir / "pipeline.yaml";
  std::ofstream(pipeline) << "name: live-view-test\n"
                             "nodes:\n"
                             "  - id: camera\n"
                             "    stage: io.image_sequence\n"
                             "    params: {pattern: \"frame*.png\", camera: cam}\n"
                          << "  - id: view\n    stage: " << stage << "\n    params: " << params
                          << "\n    inputs: {images: [camera.image]}\n";
  return pipeline;
}

// Pixels of `image` within `tolerance` (per channel) of `colour`.
inline int count_colour(const cv::Mat& image, const cv::Vec3b& colour, int tolerance = 12) {
  int count = 0;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      if (std::abs(p[0] - colour[0]) <= tolerance && std::abs(p[1] - colour[1]) <= tolerance &&
          std::abs(p[2] - colour[2]) <= tolerance)
        ++count;
    }
  return count;
}

inline nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

inline std::string show(const ProcessResult& r) {
  return "exit " + std::to_string(r.exit_code) + (r.timed_out ? " (timed out)" : "") + "\n--- stdout ---\n" + r.out +
         "\n--- stderr ---\n" + r.err;
}

// `visionpipe args...` on a thread of its own; its stderr so far is readable while it runs.
class BackgroundRun {
 public:
  explicit BackgroundRun(std::vector<std::string> args, std::chrono::seconds limit = std::chrono::seconds(180)) {
    thread_ = std::thread([this, args = std::move(args), limit] {
      ProcessResult r = visionpipe::cli_test::run_with_terminal_stderr(
          VISIONPIPE_CLI, args,
          [this](pid_t, const std::string& err) {
            std::lock_guard lock(mutex_);
            err_ = err;
          },
          limit);
      result_.set_value(std::move(r));
    });
  }
  ~BackgroundRun() {
    if (thread_.joinable()) thread_.join();
  }
  std::string err() const {
    std::lock_guard lock(mutex_);
    return err_;
  }
  // Polls stderr until it holds `text` (true) or `limit` passed (false).
  bool wait_for(const std::string& text, std::chrono::seconds limit = std::chrono::seconds(60)) const {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
      if (err().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }
  ProcessResult wait() {
    ProcessResult r = result_.get_future().get();
    thread_.join();
    return r;
  }

 private:
  mutable std::mutex mutex_;
  std::string err_;
  std::promise<ProcessResult> result_;
  std::thread thread_;
};

}  // namespace view_test
