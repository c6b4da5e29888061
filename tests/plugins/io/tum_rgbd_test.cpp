// io.tum_rgbd through the one-stage harness, on tiny recordings the tests write in the TUM layout
// (rgb.txt, depth.txt, rgb/*.png, 16-bit depth/*.png): association as associate.py makes it,
// depth in metres, exact timestamps, and every error a user can cause.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <visionpipe/types.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Image;

std::string tum_yaml(const std::string& params) { return "stage: io.tum_rgbd\nparams: " + params + "\n"; }

// A recording with rgb frames at `rgb_times` and depth frames at `depth_times` (seconds, written as
// given). Each rgb image is 4x3 BGR filled with its row number; each depth image 4x3 16-bit filled
// with 5000 * (row + 1), i.e. row + 1 metres.
void write_recording(const ScratchDir& dir, const std::vector<std::string>& rgb_times,
                     const std::vector<std::string>& depth_times) {
  fs::create_directories(dir / "rgb");
  fs::create_directories(dir / "depth");
  std::string rgb_list = "# color images\n# file: 'test.bag'\n# timestamp filename\n";
  for (size_t i = 0; i < rgb_times.size(); ++i) {
    const std::string name = "rgb/" + rgb_times[i] + ".png";
    ASSERT_TRUE(cv::imwrite((dir / name).string(), cv::Mat(3, 4, CV_8UC3, cv::Scalar::all(static_cast<double>(i)))));
    rgb_list += rgb_times[i] + " " + name + "\n";
  }
  std::string depth_list = "# depth maps\n# file: 'test.bag'\n# timestamp filename\n";
  for (size_t i = 0; i < depth_times.size(); ++i) {
    const std::string name = "depth/" + depth_times[i] + ".png";
    ASSERT_TRUE(cv::imwrite((dir / name).string(), cv::Mat(3, 4, CV_16UC1, cv::Scalar(5000.0 * static_cast<double>(i + 1)))));
    depth_list += depth_times[i] + " " + name + "\n";
  }
  write_text(dir / "rgb.txt", rgb_list);
  write_text(dir / "depth.txt", depth_list);
}

struct Replayed {
  std::vector<std::int64_t> timestamps;
  std::vector<int> rgb_rows;      // which rgb row each pair holds
  std::vector<double> depth_m;    // the depth of each pair (tells the depth row)
};

Replayed replay(visionpipe::testing::StageHarness& h) {
  while (h.run_frame()) {
  }
  Replayed r;
  for (const auto& p : h.outputs("rgb")) {
    r.timestamps.push_back(p.timestamp_ns());
    r.rgb_rows.push_back(p.as<Image>()->mat.at<cv::Vec3b>(0, 0)[0]);
  }
  for (const auto& d : h.outputs_as<Image>("depth")) r.depth_m.push_back(d->mat.at<float>(0, 0));
  return r;
}

TEST(TumRgbd, PairsByNearestTimeAndEmitsDepthInMetres) {
  ScratchDir dir;
  // rgb 3 (1.100) has no depth within 20 ms; depth 2 (1.300) no rgb.
  write_recording(dir, {"1.000000", "1.033000", "1.066000", "1.100000"}, {"1.005000", "1.060000", "1.300000"});
  auto h = make_stage(tum_yaml("{folder: .}"), dir.path());
  const Replayed r = replay(h);
  EXPECT_EQ(r.rgb_rows, (std::vector<int>{0, 2}));
  EXPECT_EQ(r.depth_m, (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(r.timestamps, (std::vector<std::int64_t>{1'000'000'000, 1'066'000'000}));  // the rgb stamps
  const auto depth = h.outputs_as<Image>("depth")[0];
  EXPECT_EQ(depth->mat.type(), CV_32FC1);
  EXPECT_EQ(depth->camera, "depth");
  EXPECT_EQ(depth->source, (dir / "depth/1.005000.png").string());
  const auto rgb = h.outputs_as<Image>("rgb")[0];
  EXPECT_EQ(rgb->mat.type(), CV_8UC3);
  EXPECT_EQ(rgb->camera, "rgb");
  h.close();
  const auto m = h.metrics().values;
  EXPECT_EQ(m.at("frames_count"), 2);
  EXPECT_EQ(m.at("rgb_unpaired_count"), 2);  // 1.033 (28 and 27 ms from the nearest depth frames) and 1.100
  EXPECT_EQ(m.at("depth_unpaired_count"), 1);
}

// associate.py takes the closest candidates first: depth 1.008 goes to rgb 1.010 (2 ms), not to
// rgb 1.000 (8 ms) that comes first in time.
TEST(TumRgbd, ClosestCandidatesArePairedFirst) {
  ScratchDir dir;
  write_recording(dir, {"1.000", "1.010"}, {"1.008"});
  auto h = make_stage(tum_yaml("{folder: .}"), dir.path());
  const Replayed r = replay(h);
  EXPECT_EQ(r.rgb_rows, (std::vector<int>{1}));
  EXPECT_EQ(r.timestamps, (std::vector<std::int64_t>{1'010'000'000}));
}

TEST(TumRgbd, ToleranceScaleStartAndLimitApply) {
  ScratchDir dir;
  write_recording(dir, {"10.00", "10.05", "10.10", "10.15"}, {"10.03", "10.08", "10.13", "10.18"});
  {
    auto h = make_stage(tum_yaml("{folder: .}"), dir.path());  // 30 ms apart: beyond 20 ms
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find("has a depth frame"), std::string::npos) << message;
    EXPECT_NE(message.find("tolerance_ms = 20"), std::string::npos) << message;
  }
  auto h = make_stage(tum_yaml("{folder: ., tolerance_ms: 40, depth_scale: 1000, start: 1, limit: 2}"), dir.path());
  const Replayed r = replay(h);
  // The 20 ms candidates win over the 30 ms ones: pairs (rgb 1, depth 0), (2, 1), (3, 2); start 1
  // and limit 2 keep the last two.
  EXPECT_EQ(r.rgb_rows, (std::vector<int>{2, 3}));
  ASSERT_EQ(r.depth_m.size(), 2u);
  EXPECT_NEAR(r.depth_m[0], 10.0, 1e-5);  // 5000 * 2 / 1000
  EXPECT_NEAR(r.depth_m[1], 15.0, 1e-5);  // 5000 * 3 / 1000
  EXPECT_EQ(r.timestamps, (std::vector<std::int64_t>{10'100'000'000, 10'150'000'000}));
}

TEST(TumRgbd, ListErrorsNameFileAndLine) {
  ScratchDir dir;
  write_recording(dir, {"1.0", "1.1"}, {"1.0", "1.1"});
  write_text(dir / "rgb.txt", "# timestamp filename\n1.1 rgb/1.1.png\n1.0 rgb/1.0.png\n");
  auto order = make_stage(tum_yaml("{folder: .}"), dir.path());
  std::string message = error_of([&] { order.run_frame(); });
  EXPECT_NE(message.find((dir / "rgb.txt").string() + ":3: timestamp 1.000000000 s is before that of line 2"),
            std::string::npos)
      << message;

  write_text(dir / "rgb.txt", "1.0 rgb/1.0.png\n1.1\n");
  auto fields = make_stage(tum_yaml("{folder: .}"), dir.path());
  message = error_of([&] { fields.run_frame(); });
  EXPECT_NE(message.find((dir / "rgb.txt").string() + ":2: expected 2 fields (timestamp, file name), got 1"),
            std::string::npos)
      << message;

  write_text(dir / "rgb.txt", "1.0 rgb/1.0.png\n1.1 rgb/missing.png\n");
  auto missing = make_stage(tum_yaml("{folder: .}"), dir.path());
  message = error_of([&] { missing.run_frame(); });
  EXPECT_NE(message.find((dir / "rgb.txt").string() + ":2: the listed file"), std::string::npos) << message;
  EXPECT_NE(message.find("missing.png' does not exist"), std::string::npos) << message;

  fs::remove(dir / "depth.txt");
  auto no_list = make_stage(tum_yaml("{folder: .}"), dir.path());
  message = error_of([&] { no_list.run_frame(); });
  EXPECT_NE(message.find((dir / "depth.txt").string() + "' does not exist"), std::string::npos) << message;
}

TEST(TumRgbd, DepthThatIsNotSixteenBitFailsNamingTheFileAndFrame) {
  ScratchDir dir;
  write_recording(dir, {"1.0", "1.1"}, {"1.0", "1.1"});
  ASSERT_TRUE(cv::imwrite((dir / "depth/1.1.png").string(), cv::Mat(3, 4, CV_8UC1, cv::Scalar(9))));
  auto h = make_stage(tum_yaml("{folder: .}"), dir.path());
  EXPECT_TRUE(h.run_frame());
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("frame 1: depth image '" + (dir / "depth/1.1.png").string() + "' is not 16-bit"),
            std::string::npos)
      << message;
}

TEST(TumRgbd, BadParametersAreRefusedNamingTheKey) {
  ScratchDir dir;
  write_recording(dir, {"1.0"}, {"1.0"});
  for (const auto& [params, key] : std::vector<std::pair<std::string, std::string>>{
           {"{folder: ., tolerance_ms: 0}", "tolerance_ms"},
           {"{folder: ., depth_scale: 0}", "depth_scale"},
           {"{folder: ., color: rgb}", "color"},
           {"{folder: ., start: -2}", "start"},
           {"{}", "folder"}}) {
    SCOPED_TRACE(params);
    // An init-capture: clang 14 (the sanitizer build's compiler) cannot capture a structured binding.
    const std::string message = error_of([&, &params = params] { make_stage(tum_yaml(params), dir.path()); });
    EXPECT_NE(message.find(key), std::string::npos) << message;
  }
  auto past = make_stage(tum_yaml("{folder: ., start: 1}"), dir.path());
  EXPECT_NE(error_of([&] { past.run_frame(); }).find("start = 1 skips all 1"), std::string::npos);
}

}  // namespace
