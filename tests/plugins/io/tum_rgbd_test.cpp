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

// io.tum_rgbd_writer: what it writes io.tum_rgbd reads back, stamps and depth to the 16-bit step
// (1 / depth_scale m), holes and depths past the 16 bits as 0 (the latter counted); the lists come
// at close, so an unfinished recording is refused by the reader; its input mistakes.
TEST(TumRgbdWriter, WritesARecordingTheReaderReadsBack) {
  ScratchDir dir;
  auto w = make_stage("stage: io.tum_rgbd_writer\nparams: {folder: " + (dir / "rec").string() + "}\n", dir.path());
  cv::Mat depth(3, 4, CV_32FC1, cv::Scalar(1.23456f));
  depth.at<float>(0, 1) = 0.0f;    // no measurement
  depth.at<float>(0, 2) = 20.0f;   // past 65535 / 5000 = 13.107 m
  for (int k = 0; k < 3; ++k) {
    const std::int64_t t = 1'305'031'102'175'304'000LL + k * 33'333'000LL;
    w.push("rgb", visionpipe::Packet::make(Image{cv::Mat(3, 4, CV_8UC3, cv::Scalar::all(10.0 * k)), "rgb"}, k, t));
    w.push("depth", visionpipe::Packet::make(Image{depth, "depth"}, k, t));
    ASSERT_TRUE(w.run_frame());
  }
  EXPECT_TRUE(fs::exists(dir / "rec/rgb/1305031102.175304.png"));
  EXPECT_FALSE(fs::exists(dir / "rec/rgb.txt")) << "the lists are written at close";
  w.close();
  EXPECT_EQ(w.metrics().values.at("frames_written_count"), 3);
  EXPECT_EQ(w.metrics().values.at("depth_out_of_range_count"), 3);

  auto r = make_stage(tum_yaml("{folder: " + (dir / "rec").string() + "}"), dir.path());
  const Replayed replayed = replay(r);
  ASSERT_EQ(replayed.timestamps.size(), 3u);
  EXPECT_EQ(replayed.timestamps[1], 1'305'031'102'208'637'000LL) << "the time to the microsecond";
  EXPECT_EQ(replayed.rgb_rows, (std::vector<int>{0, 10, 20}));
  const auto back = r.outputs_as<Image>("depth")[0]->mat;
  EXPECT_NEAR(back.at<float>(1, 1), 1.23456, 0.5 / 5000) << "within half a 16-bit step";
  EXPECT_EQ(back.at<float>(0, 1), 0.0f);
  EXPECT_EQ(back.at<float>(0, 2), 0.0f) << "beyond the 16 bits: no measurement";
}

TEST(TumRgbdWriter, RefusesDepthThatIsNotRegisteredOrNotMetres) {
  ScratchDir dir;
  const std::string yaml = "stage: io.tum_rgbd_writer\nparams: {folder: " + (dir / "rec").string() + "}\n";
  const auto frame_error = [&](const cv::Mat& rgb, const cv::Mat& depth) {
    auto w = make_stage(yaml, dir.path());
    w.push("rgb", visionpipe::Packet::make(Image{rgb, "rgb"}, 0, 0));
    w.push("depth", visionpipe::Packet::make(Image{depth, "depth"}, 0, 0));
    return error_of([&] { w.run_frame(); });
  };
  const cv::Mat rgb(3, 4, CV_8UC3, cv::Scalar::all(0));
  EXPECT_NE(frame_error(rgb, cv::Mat(6, 8, CV_32FC1, cv::Scalar(1))).find("registered to the colour image"),
            std::string::npos);
  EXPECT_NE(frame_error(rgb, cv::Mat(3, 4, CV_16UC1, cv::Scalar(1))).find("CV_32FC1 metres"), std::string::npos);
  EXPECT_NE(frame_error(cv::Mat(3, 4, CV_32FC3, cv::Scalar::all(0)), cv::Mat(3, 4, CV_32FC1, cv::Scalar(1)))
                .find("8-bit with 1 or 3 channels"),
            std::string::npos);
  auto twice = make_stage(yaml, dir.path());
  const auto push = [&](int k) {
    twice.push("rgb", visionpipe::Packet::make(Image{rgb, "rgb"}, k, 1000 + k));  // 1 ns apart
    twice.push("depth", visionpipe::Packet::make(Image{cv::Mat(3, 4, CV_32FC1, cv::Scalar(1)), "depth"}, k, 1000 + k));
  };
  push(0);
  ASSERT_TRUE(twice.run_frame());
  push(1);
  const std::string collision = error_of([&] { twice.run_frame(); });
  EXPECT_NE(collision.find("would have one name"), std::string::npos) << collision;
  EXPECT_NE(error_of([&] { make_stage("stage: io.tum_rgbd_writer\nparams: {depth_scale: 0}\n", dir.path()); })
                .find("depth_scale"),
            std::string::npos);
}
