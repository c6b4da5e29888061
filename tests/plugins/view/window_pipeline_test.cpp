// view.window for real, on an X server (ctest runs this binary under xvfb-run; without Xvfb it is
// skipped, saying so): `visionpipe run` shows a paused pipeline's frame in a HighGUI window, a grab
// of the screen (xwd, xwdtopnm) shows the frame's colour, `n` (xdotool) steps to the next frame,
// and `q` ends the run cleanly.
#include <cstdlib>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "live_support.hpp"

namespace {

using namespace view_test;
using testing::HasSubstr;
using visionpipe::cli_test::run_process;

// The screen as an image: xwd's dump of the root window converted by netpbm to a PPM OpenCV reads.
cv::Mat grab_screen(const fs::path& dir) {
  const fs::path file = dir / "screen.ppm";
  const auto r = run_process("/bin/sh", {"-c", "xwd -root -silent | xwdtopnm > '" + file.string() + "' 2>/dev/null"},
                             std::chrono::seconds(60));
  if (r.exit_code != 0) return {};
  return cv::imread(file.string(), cv::IMREAD_COLOR);
}

// Grabs the screen until `colour` covers most of a frame; the last grab's count.
int wait_for_colour_on_screen(const fs::path& dir, const cv::Vec3b& colour) {
  int count = 0;
  for (int attempt = 0; attempt < 300; ++attempt) {
    const cv::Mat screen = grab_screen(dir);
    count = screen.empty() ? 0 : count_colour(screen, colour, 2);
    if (count >= kFrameWidth * kFrameHeight) return count;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return count;
}

// The window's X id (xdotool search), empty after the time limit.
std::string window_id(const std::string& title) {
  for (int attempt = 0; attempt < 300; ++attempt) {
    const auto r = run_process("/usr/bin/xdotool", {"search", "--name", "^" + title + "$"}, std::chrono::seconds(30));
    if (r.exit_code == 0 && !r.out.empty()) return r.out.substr(0, r.out.find('\n'));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return {};
}

// A key typed into the window: the pointer over it (focus follows the pointer without a window
// manager), then a real key event (XTEST).
void press(const std::string& window, const std::string& key) {
  const auto move = run_process("/usr/bin/xdotool", {"mousemove", "--window", window, "20", "40"});
  ASSERT_EQ(move.exit_code, 0) << show(move);
  const auto typed = run_process("/usr/bin/xdotool", {"key", key});
  ASSERT_EQ(typed.exit_code, 0) << show(typed);
}

class ViewWindowPipeline : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* display = std::getenv("DISPLAY");
    if (display == nullptr || *display == '\0')
      GTEST_SKIP() << "no X display: this test runs under xvfb-run (Debian package xvfb, installed by .ci/setup)";
    for (const char* tool : {"/usr/bin/xwd", "/usr/bin/xwdtopnm", "/usr/bin/xdotool"})
      ASSERT_TRUE(fs::exists(tool)) << tool << " is missing (.ci/setup installs x11-apps, netpbm and xdotool)";
  }
};

TEST_F(ViewWindowPipeline, TheWindowShowsTheFrameNStepsAndQEndsTheRun) {
  const fs::path dir = scratch_dir("window");
  const fs::path pipeline = write_pipeline(dir, "view.window", "{title: view-test, start_paused: true}");
  BackgroundRun run({"run", pipeline.string(), "--output", (dir / "out").string()});
  const std::string window = window_id("view-test");
  ASSERT_FALSE(window.empty()) << run.err();

  // Paused on frame 0: its colour fills a frame's area of the screen, the next frame's is nowhere.
  EXPECT_GE(wait_for_colour_on_screen(dir, kFrameColours[0]), kFrameWidth * kFrameHeight) << run.err();
  EXPECT_EQ(count_colour(grab_screen(dir), kFrameColours[1], 2), 0);

  press(window, "n");
  EXPECT_GE(wait_for_colour_on_screen(dir, kFrameColours[1]), kFrameWidth * kFrameHeight) << run.err();

  press(window, "q");
  const ProcessResult r = run.wait();
  EXPECT_EQ(r.exit_code, 0) << show(r);
  EXPECT_THAT(r.err, HasSubstr("ends the run"));
  const auto metrics = read_json(dir / "out" / "metrics.json").at("view");
  EXPECT_GE(metrics.at("frames_shown_count").get<double>(), 2);
  EXPECT_GE(metrics.at("keys_count").get<double>(), 2);
  EXPECT_EQ(read_json(dir / "out" / "timing.json").at("interrupted"), false);
  fs::remove_all(dir);
}

}  // namespace
