// io.video through the one-stage harness, on OpenCV's Megamind.avi sample (Debian's opencv-doc;
// the tests that need it skip, visibly, when it is not installed).
#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/videoio.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Image;

const fs::path kMegamind = "/usr/share/doc/opencv-doc/examples/data/Megamind.avi";
// Megamind.avi up to the start of its 'movi' list (at 0x2800, +12 bytes for the list's header):
// every header, no frame.
constexpr size_t kHeaderOnlyBytes = 0x2800 + 12;

#define SKIP_WITHOUT_MEGAMIND()                                                                \
  if (!fs::exists(kMegamind)) GTEST_SKIP() << kMegamind.string() << " is not installed (apt install opencv-doc)"

std::string video_yaml(const std::string& params) { return "stage: io.video\nparams: " + params + "\n"; }

TEST(Video, ReadsFramesWithPositionTimestamps) {
  SKIP_WITHOUT_MEGAMIND();
  ScratchDir dir;
  auto h = make_stage(video_yaml("{path: " + kMegamind.string() + ", camera: mm, max_frames: 4}"), dir.path());
  while (h.run_frame()) {
  }
  const auto& packets = h.outputs("image");
  ASSERT_EQ(packets.size(), 4u);
  // 23.976 frames per second: frame k starts at k * 41.708 ms.
  for (size_t k = 0; k < packets.size(); ++k) {
    const auto image = packets[k].as<Image>();
    EXPECT_EQ(image->mat.size(), cv::Size(720, 528));
    EXPECT_EQ(image->mat.type(), CV_8UC3);
    EXPECT_EQ(image->camera, "mm");
    EXPECT_NEAR(static_cast<double>(packets[k].timestamp_ns()), k * 41'708'375.0, 1e6) << "frame " << k;
  }
  // The same pixels as OpenCV's own reader gives.
  cv::VideoCapture reference(kMegamind.string());
  for (size_t k = 0; k < packets.size(); ++k) {
    cv::Mat expected;
    ASSERT_TRUE(reference.read(expected));
    EXPECT_EQ(cv::norm(packets[k].as<Image>()->mat, expected, cv::NORM_INF), 0) << "frame " << k;
  }
  // Each frame owns its pixels: the capture must not decode the next frame into an emitted one.
  EXPECT_NE(packets[0].as<Image>()->mat.data, packets[1].as<Image>()->mat.data);
  EXPECT_GT(cv::norm(packets[0].as<Image>()->mat, packets[3].as<Image>()->mat, cv::NORM_L1), 0);
  h.close();
  EXPECT_EQ(h.metrics().values.at("frames_count"), 4);
}

TEST(Video, GrayAndEndOfStreamAtTheEndOfTheFile) {
  SKIP_WITHOUT_MEGAMIND();
  ScratchDir dir;
  auto h = make_stage(video_yaml("{path: " + kMegamind.string() + ", color: gray}"), dir.path());
  std::uint64_t frames = 0;
  while (h.run_frame()) ++frames;
  EXPECT_EQ(frames, 270u);  // the whole file, then end of stream
  const auto& packets = h.outputs("image");
  ASSERT_EQ(packets.size(), 270u);
  EXPECT_EQ(packets.back().as<Image>()->mat.type(), CV_8UC1);
  for (size_t k = 1; k < packets.size(); ++k)
    ASSERT_GT(packets[k].timestamp_ns(), packets[k - 1].timestamp_ns()) << "frame " << k;
}

TEST(Video, MissingFileIsNamed) {
  ScratchDir dir;
  auto h = make_stage(video_yaml("{path: clips/none.avi}"), dir.path());
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find((dir / "clips/none.avi").string()), std::string::npos) << message;
}

TEST(Video, FileThatIsNoVideoIsNamed) {
  ScratchDir dir;
  write_text(dir / "fake.avi", "not a video at all");
  auto h = make_stage(video_yaml("{path: fake.avi}"), dir.path());
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find((dir / "fake.avi").string()), std::string::npos) << message;
  EXPECT_NE(message.find("cannot open"), std::string::npos) << message;
}

// A file a backend opens but decodes no frame from (here the container's headers without the
// frames) must not pass for an empty but successful run: an error naming the file, or with
// allow_empty a warning and an empty stream.
TEST(Video, FileThatYieldsNoFrameIsAnErrorUnlessAllowedEmpty) {
  SKIP_WITHOUT_MEGAMIND();
  ScratchDir dir;
  {
    std::ifstream in(kMegamind, std::ios::binary);
    std::string head(kHeaderOnlyBytes, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    write_text(dir / "headers_only.avi", head);
  }
  auto h = make_stage(video_yaml("{path: headers_only.avi}"), dir.path());
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find((dir / "headers_only.avi").string()), std::string::npos) << message;
  EXPECT_NE(message.find("yields no frame"), std::string::npos) << message;
  EXPECT_NE(message.find("allow_empty"), std::string::npos) << message;

  auto allowed = make_stage(video_yaml("{path: headers_only.avi, allow_empty: true}"), dir.path());
  EXPECT_FALSE(allowed.run_frame()) << "end of stream at once";
  allowed.close();
  EXPECT_EQ(allowed.metrics().values.at("frames_count"), 0);
}

TEST(Video, CameraThatDoesNotExistIsNamed) {
  ScratchDir dir;
  auto h = make_stage(video_yaml("{device: 999}"), dir.path());
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("camera 999"), std::string::npos) << message;
}

struct BadParamsCase {
  const char* name;
  const char* params;
  const char* expected;
};

// Every case must be refused when the stage is built, with a message holding `expected`.
TEST(Video, BadParamsAreRefusedWithTheKeyAndReason) {
  const BadParamsCase cases[] = {
      {"file_and_device", "{path: a.avi, device: 0}", "not both"},
      {"neither", "{}", "set `path`"},
      {"device_below_range", "{device: -2}", "device"},
      {"color_unchanged", "{path: a.avi, color: unchanged}", "color"},
      {"max_frames_negative", "{path: a.avi, max_frames: -1}", "max_frames"}};
  ScratchDir dir;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string message = error_of([&] { make_stage(video_yaml(c.params), dir.path()); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

}  // namespace
