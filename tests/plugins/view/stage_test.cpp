// view.web and view.window through the one-stage harness: bad parameters refused at validate
// time naming the key, view.window without a display, and view.web's endpoints (a frame served
// and decoded, the buttons' pause / step / quit) with cpp-httplib's client.
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using testing::HasSubstr;
using visionpipe::Image;

// A port nobody listens on now (the kernel's pick, released again): the harness cannot report
// the one view.web picked for port 0.
int free_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(s, reinterpret_cast<sockaddr*>(&address), sizeof address);
  socklen_t length = sizeof address;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&address), &length);
  ::close(s);
  return ntohs(address.sin_port);
}

Image solid(const cv::Vec3b& colour) {
  return Image{cv::Mat(60, 80, CV_8UC3, cv::Scalar(colour[0], colour[1], colour[2])), "cam"};
}

// The mean colour of the middle of the first tile of a served view (JPEG: near, not exact).
cv::Vec3d tile_colour(const std::string& jpeg) {
  const cv::Mat view = cv::imdecode(cv::Mat(1, static_cast<int>(jpeg.size()), CV_8UC1, const_cast<char*>(jpeg.data())),
                                    cv::IMREAD_COLOR);
  if (view.empty()) return {-1, -1, -1};
  const cv::Scalar mean = cv::mean(view(cv::Rect(20, 20 + 20, 40, 20)));  // below the 20 px label strip
  return {mean[0], mean[1], mean[2]};
}

bool near(const cv::Vec3d& a, const cv::Vec3b& b) { return cv::norm(a - cv::Vec3d(b)) < 12; }

TEST(ViewWeb, HostOtherThanLoopbackNeedsAllowRemote) {
  ScratchDir dir;
  const std::string message =
      error_of([&] { make_stage("stage: view.web\nparams: {host: 0.0.0.0}\n", dir.path()); });
  EXPECT_THAT(message, HasSubstr("host"));
  EXPECT_THAT(message, HasSubstr("allow_remote: true"));
  // Loopback spellings pass; with allow_remote any address does.
  for (const char* host : {"127.0.0.1", "127.0.0.2", "localhost", "::1"})
    EXPECT_NO_THROW(make_stage(std::string("stage: view.web\nparams: {host: '") + host + "'}\n", dir.path())) << host;
  EXPECT_NO_THROW(make_stage("stage: view.web\nparams: {host: 0.0.0.0, allow_remote: true}\n", dir.path()));
}

TEST(ViewWeb, BadParametersAreRefusedNamingTheKey) {
  ScratchDir dir;
  for (const auto& [params, key] :
       {std::pair{"{port: 70000}", "port"}, std::pair{"{port: -1}", "port"}, std::pair{"{jpeg_quality: 0}", "jpeg_quality"},
        std::pair{"{positions_intrinsics: [1, 2, 3]}", "positions_intrinsics"}, std::pair{"{columns: -2}", "columns"},
        std::pair{"{host: ''}", "host"}}) {
    const std::string yaml = std::string("stage: view.web\nparams: ") + params + "\n";  // no binding in the lambda (clang 14)
    const std::string message = error_of([&] { make_stage(yaml, dir.path()); });
    EXPECT_THAT(message, HasSubstr(key)) << params;
  }
}

TEST(ViewWeb, ServesTheLatestFrameAndItsButtonsPauseStepAndQuit) {
  ScratchDir dir;
  const int port = free_port();
  auto h = make_stage("stage: view.web\nparams: {port: " + std::to_string(port) + ", jpeg_quality: 95}\n", dir.path());
  const cv::Vec3b red(0, 0, 255), green(0, 255, 0), blue(255, 0, 0);
  h.push("images", solid(red));
  ASSERT_TRUE(h.run_frame());

  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(std::chrono::seconds(30));
  auto frame = client.Get("/frame.jpg");
  ASSERT_TRUE(frame) << httplib::to_string(frame.error());
  ASSERT_EQ(frame->status, 200);
  EXPECT_EQ(frame->get_header_value("Content-Type"), "image/jpeg");
  EXPECT_EQ(frame->get_header_value("X-Frame-Index"), "0");
  EXPECT_TRUE(near(tile_colour(frame->body), red)) << tile_colour(frame->body);
  auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_THAT(page->body, HasSubstr("<img id=\"view\""));
  EXPECT_THAT(page->body, HasSubstr("/stream"));

  // Paused, the next frame blocks in process() until a step; the served frame follows.
  auto paused = client.Post("/pause");
  ASSERT_TRUE(paused);
  EXPECT_EQ(nlohmann::json::parse(paused->body).at("state"), "paused");
  h.push("images", solid(green));
  std::thread stepper([port] {
    httplib::Client c("127.0.0.1", port);
    // Step only once the pipeline waits on frame 1 (it is shown before the wait).
    for (int i = 0; i < 3000; ++i) {
      auto s = c.Get("/status");
      if (s && nlohmann::json::parse(s->body).at("frame_index") == 1) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    c.Post("/step");
  });
  ASSERT_TRUE(h.run_frame());  // returns after the step
  stepper.join();
  frame = client.Get("/frame.jpg");
  ASSERT_TRUE(frame);
  EXPECT_EQ(frame->get_header_value("X-Frame-Index"), "1");
  EXPECT_TRUE(near(tile_colour(frame->body), green)) << tile_colour(frame->body);
  EXPECT_FALSE(h.end_run_requested());

  // Quit: the next call ends the run (and does not wait, although still paused).
  ASSERT_TRUE(client.Post("/quit"));
  h.push("images", solid(blue));
  ASSERT_TRUE(h.run_frame());
  EXPECT_TRUE(h.end_run_requested());
  h.close();
  const auto metrics = h.metrics().values;
  EXPECT_EQ(metrics.at("frames_shown_count"), 3);
  EXPECT_GE(metrics.at("requests_count"), 6);
  EXPECT_GE(metrics.at("jpeg_encoded_count"), 2);
  EXPECT_GT(metrics.at("jpeg_encode_mean_ms"), 0);
  EXPECT_GT(metrics.at("paused_ms"), 0);
  // Closed: nothing listens any more.
  httplib::Client after("127.0.0.1", port);
  EXPECT_FALSE(after.Get("/status"));
}

TEST(ViewWeb, StopRequestEndsAPause) {
  ScratchDir dir;
  auto h = make_stage("stage: view.web\nparams: {start_paused: true}\n", dir.path());
  h.request_stop();  // as Ctrl-C: the paused sink must not wait for a click
  h.push("images", solid(cv::Vec3b(1, 2, 3)));
  ASSERT_TRUE(h.run_frame());
  h.close();
  EXPECT_EQ(h.metrics().values.at("frames_shown_count"), 1);
}

TEST(ViewWeb, APortInUseIsAnOpenErrorNamingIt) {
  ScratchDir dir;
  // Someone else listens on the port (a plain socket).
  const int busy = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(busy, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(::listen(busy, 1), 0);
  socklen_t length = sizeof address;
  ::getsockname(busy, reinterpret_cast<sockaddr*>(&address), &length);
  const int port = ntohs(address.sin_port);
  auto h = make_stage("stage: view.web\nparams: {port: " + std::to_string(port) + "}\n", dir.path());
  h.push("images", solid(cv::Vec3b(1, 2, 3)));
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_THAT(message, HasSubstr("open"));
  EXPECT_THAT(message, HasSubstr("127.0.0.1:" + std::to_string(port)));
  ::close(busy);
}

TEST(ViewWindow, WithoutADisplayOpenFailsNamingTheStageAndSuggestingViewWeb) {
  ScratchDir dir;
  std::optional<std::string> display;
  if (const char* d = std::getenv("DISPLAY")) display = d;
  ::unsetenv("DISPLAY");
  auto h = make_stage("stage: view.window\n", dir.path());
  h.push("images", solid(cv::Vec3b(1, 2, 3)));
  const std::string message = error_of([&] { h.run_frame(); });
  if (display) ::setenv("DISPLAY", display->c_str(), 1);
  EXPECT_THAT(message, HasSubstr("view.window"));
  EXPECT_THAT(message, HasSubstr("DISPLAY is not set"));
  EXPECT_THAT(message, HasSubstr("view.web"));
}

TEST(ViewWindow, ADisplayNobodyServesIsTheSameClearError) {
  ScratchDir dir;
  std::optional<std::string> display;
  if (const char* d = std::getenv("DISPLAY")) display = d;
  ::setenv("DISPLAY", ":4711", 1);  // no X server there
  auto h = make_stage("stage: view.window\n", dir.path());
  h.push("images", solid(cv::Vec3b(1, 2, 3)));
  const std::string message = error_of([&] { h.run_frame(); });
  if (display) ::setenv("DISPLAY", display->c_str(), 1);
  else ::unsetenv("DISPLAY");
  EXPECT_THAT(message, HasSubstr("cannot connect to the X server at DISPLAY=:4711"));
  EXPECT_THAT(message, HasSubstr("view.web"));
}

TEST(ViewWindow, BadParametersAreRefusedNamingTheKey) {
  ScratchDir dir;
  for (const auto& [params, key] : {std::pair{"{tile_width: -1}", "tile_width"}, std::pair{"{columns: 100}", "columns"},
                                    std::pair{"{host: 127.0.0.1}", "host"}}) {
    const std::string yaml = std::string("stage: view.window\nparams: ") + params + "\n";  // clang 14: see above
    const std::string message = error_of([&] { make_stage(yaml, dir.path()); });
    EXPECT_THAT(message, HasSubstr(key)) << params;
  }
}

}  // namespace
