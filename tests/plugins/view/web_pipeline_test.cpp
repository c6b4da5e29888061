// view.web for real: `visionpipe run` serves the view of a pipeline over solid-colour frames,
// headless Chromium opens the page and its screenshot shows the current frame's colour, a plain
// HTTP client decodes /frame.jpg, the step button moves the stream one frame, quit ends the run.
#include <regex>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "live_support.hpp"

namespace {

using namespace view_test;
using testing::HasSubstr;

const char* const kChromium = "/usr/bin/chromium";

cv::Mat decode(const std::string& jpeg) {
  return cv::imdecode(cv::Mat(1, static_cast<int>(jpeg.size()), CV_8UC1, const_cast<char*>(jpeg.data())),
                      cv::IMREAD_COLOR);
}

// Polls the run's log for the URL view.web logs; its port, 0 after the time limit.
int logged_port(const BackgroundRun& run) {
  const std::regex url(R"(live view at http://127\.0\.0\.1:(\d+)/)");
  for (int attempt = 0; attempt < 1200; ++attempt) {
    std::smatch match;
    const std::string err = run.err();
    if (std::regex_search(err, match, url)) return std::stoi(match[1]);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return 0;
}

// Polls /frame.jpg until it is frame `index`; the decoded view, empty after the time limit.
cv::Mat frame_jpg(httplib::Client& client, int index) {
  for (int attempt = 0; attempt < 600; ++attempt) {
    auto r = client.Get("/frame.jpg");
    if (r && r->status == 200 && r->get_header_value("X-Frame-Index") == std::to_string(index)) return decode(r->body);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return {};
}

TEST(ViewWebPipeline, ChromiumShowsTheCurrentFrameStepMovesItAndQuitEndsTheRun) {
  const fs::path dir = scratch_dir("web");
  const fs::path pipeline = write_pipeline(dir, "view.web", "{port: 0, start_paused: true, jpeg_quality: 95}");
  BackgroundRun run({"run", pipeline.string(), "--output", (dir / "out").string()});
  const int port = logged_port(run);
  ASSERT_GT(port, 0) << run.err();
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(std::chrono::seconds(30));

  // Paused on frame 0 (start_paused): that is the current frame.
  const cv::Mat first = frame_jpg(client, 0);
  ASSERT_FALSE(first.empty()) << run.err();
  EXPECT_GE(count_colour(first, kFrameColours[0]), kFrameWidth * kFrameHeight * 9 / 10);

  ASSERT_TRUE(fs::exists(kChromium)) << kChromium << " is missing (.ci/setup installs chromium)";
  const fs::path shot = dir / "screenshot.png";
  const auto chromium = visionpipe::cli_test::run_process(
      kChromium, {"--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                  "--user-data-dir=" + (dir / "chromium-profile").string(), "--screenshot=" + shot.string(),
                  "--window-size=800,600", "http://127.0.0.1:" + std::to_string(port) + "/"},
      std::chrono::seconds(120));
  EXPECT_EQ(chromium.exit_code, 0) << show(chromium);
  const cv::Mat screen = cv::imread(shot.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(screen.empty()) << shot;
  // The whole frame is on the page at its own size (JPEG: near the colour, edges aside).
  EXPECT_GE(count_colour(screen, kFrameColours[0]), kFrameWidth * kFrameHeight * 9 / 10);
  EXPECT_EQ(count_colour(screen, kFrameColours[1]), 0);

  // The step button lets one frame through; the stream is paused again on frame 1.
  auto step = client.Post("/step");
  ASSERT_TRUE(step);
  const cv::Mat second = frame_jpg(client, 1);
  ASSERT_FALSE(second.empty()) << run.err();
  EXPECT_GE(count_colour(second, kFrameColours[1]), kFrameWidth * kFrameHeight * 9 / 10);
  auto status = client.Get("/status");
  ASSERT_TRUE(status);
  EXPECT_EQ(nlohmann::json::parse(status->body).at("state"), "paused");

  // Quit: the run ends cleanly (not interrupted: exit 0) after the frames in flight.
  ASSERT_TRUE(client.Post("/quit"));
  const ProcessResult r = run.wait();
  EXPECT_EQ(r.exit_code, 0) << show(r);
  EXPECT_THAT(r.err, HasSubstr("ends the run"));
  const auto metrics = read_json(dir / "out" / "metrics.json").at("view");
  EXPECT_GE(metrics.at("frames_shown_count").get<double>(), 2);
  EXPECT_GE(metrics.at("requests_count").get<double>(), 6);
  EXPECT_GE(metrics.at("jpeg_encoded_count").get<double>(), 2);
  const auto timing = read_json(dir / "out" / "timing.json");
  EXPECT_EQ(timing.at("ok"), true);
  EXPECT_EQ(timing.at("interrupted"), false);
  fs::remove_all(dir);
}

TEST(ViewWebPipeline, HoldAtEndKeepsServingTheLastFrameUntilQuit) {
  const fs::path dir = scratch_dir("hold");
  const fs::path pipeline = write_pipeline(dir, "view.web", "{hold_at_end: true}");
  BackgroundRun run({"run", pipeline.string(), "--output", (dir / "out").string()});
  ASSERT_TRUE(run.wait_for("stays open until quit or Ctrl-C")) << run.err();
  const int port = logged_port(run);
  ASSERT_GT(port, 0) << run.err();
  httplib::Client client("127.0.0.1", port);
  const cv::Mat last = frame_jpg(client, 2);
  ASSERT_FALSE(last.empty());
  EXPECT_GE(count_colour(last, kFrameColours[2]), kFrameWidth * kFrameHeight * 9 / 10);
  ASSERT_TRUE(client.Post("/quit"));
  const ProcessResult r = run.wait();
  EXPECT_EQ(r.exit_code, 0) << show(r);
  fs::remove_all(dir);
}

}  // namespace
