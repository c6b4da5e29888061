// io.euroc through the one-stage harness: the real micro recording of the shared data folder
// (streams at their own timestamps, stereo pairs, IMU span, selection) and small recordings the
// tests write in the ASL layout for every error a user can cause.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include <visionpipe/types.hpp>

#include "../stage_test_support.hpp"
#include "../stereo/stereo_test_data.hpp"
#include "recorded_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Image;
using visionpipe::ImuSample;

std::string euroc_yaml(const std::string& params) { return "stage: io.euroc\nparams: " + params + "\n"; }

std::string micro_params(const std::string& more = "") {
  return "{folder: \"" + vp_stereo_test::euroc_micro_dir().string() + "\"" + (more.empty() ? "" : ", " + more) + "}";
}

TEST(Euroc, ReplaysTheMicroRecordingAtItsOwnTimestamps) {
  VP_REQUIRE_EUROC_MICRO();
  const fs::path mav0 = vp_stereo_test::euroc_micro_dir() / "mav0";
  auto h = make_stage(euroc_yaml(micro_params()), mav0);
  const int calls = run_all(h);

  const std::vector<std::int64_t> cam0 = csv_timestamps(mav0 / "cam0/data.csv");
  ASSERT_EQ(cam0.size(), 95u);
  const auto& left = h.outputs("left");
  const auto& right = h.outputs("right");
  EXPECT_EQ(stamps_of(left), cam0);
  EXPECT_EQ(stamps_of(right), cam0);  // hardware-synchronised: cam1's first 95 rows equal cam0's
  for (size_t i = 0; i < left.size(); ++i) {
    const auto l = left[i].as<Image>();
    const auto r = right[i].as<Image>();
    ASSERT_EQ(l->camera, "cam0");
    ASSERT_EQ(r->camera, "cam1");
    ASSERT_EQ(l->mat.size(), cv::Size(752, 480));
    ASSERT_EQ(l->mat.type(), CV_8UC1);
    ASSERT_EQ(l->source, (mav0 / "cam0/data" / (std::to_string(cam0[i]) + ".png")).string());
    ASSERT_EQ(r->source, (mav0 / "cam1/data" / (std::to_string(cam0[i]) + ".png")).string());
  }
  // The IMU from the first frame to the last, inclusive: the rows of imu0/data.csv in that span.
  std::vector<std::int64_t> imu_expected;
  for (std::int64_t t : csv_timestamps(mav0 / "imu0/data.csv"))
    if (t >= cam0.front() && t <= cam0.back()) imu_expected.push_back(t);
  const auto& imu = h.outputs("imu");
  EXPECT_EQ(stamps_of(imu), imu_expected);
  EXPECT_EQ(imu_expected.size(), 941u);  // 4.7 s at 200 Hz, both ends included
  ASSERT_FALSE(imu.empty());
  EXPECT_EQ(imu[0].as<ImuSample>()->frame, "imu0");
  EXPECT_NEAR(imu[0].as<ImuSample>()->linear_acceleration[0], 9.0874956666666655, 1e-15);
  // One call per distinct timestamp: a pair and an IMU sample at the same time share a call.
  std::set<std::int64_t> all(cam0.begin(), cam0.end());
  all.insert(imu_expected.begin(), imu_expected.end());
  EXPECT_EQ(static_cast<size_t>(calls), all.size());
  EXPECT_EQ(all.size(), imu_expected.size());  // on this set every frame has an IMU row at its time
  // Ten IMU samples in every inter-frame interval (t_prev, t]: what a `between` input gets.
  for (size_t i = 1; i < cam0.size(); ++i) {
    const auto n = std::count_if(imu_expected.begin(), imu_expected.end(),
                                 [&](std::int64_t t) { return t > cam0[i - 1] && t <= cam0[i]; });
    ASSERT_EQ(n, 10) << "frame " << i;
  }
  h.close();
  const auto m = h.metrics().values;
  EXPECT_EQ(m.at("frames_count"), 95);
  EXPECT_EQ(m.at("imu_samples_count"), 941);
  EXPECT_EQ(m.at("cam1_unpaired_count"), 4);  // cam1/data.csv's 4 rows past the last image
}

TEST(Euroc, SelectsStreamsAndFrames) {
  VP_REQUIRE_EUROC_MICRO();
  const fs::path mav0 = vp_stereo_test::euroc_micro_dir() / "mav0";
  const std::vector<std::int64_t> cam0 = csv_timestamps(mav0 / "cam0/data.csv");
  {
    // mav0 itself may be named; start/limit pick frames 10..14, the IMU follows their span.
    auto h = make_stage(euroc_yaml("{folder: \"" + mav0.string() + "\", start: 10, limit: 5, stereo: false}"), mav0);
    run_all(h);
    EXPECT_EQ(stamps_of(h.outputs("left")), std::vector<std::int64_t>(cam0.begin() + 10, cam0.begin() + 15));
    EXPECT_TRUE(h.outputs("right").empty());
    const auto imu = stamps_of(h.outputs("imu"));
    ASSERT_FALSE(imu.empty());
    EXPECT_GE(imu.front(), cam0[10]);
    EXPECT_LE(imu.back(), cam0[14]);
    EXPECT_EQ(imu.size(), 41u);  // 200 ms at 200 Hz, both ends included
  }
  {
    auto h = make_stage(euroc_yaml(micro_params("imu: false, limit: 3, color: color")), mav0);
    EXPECT_EQ(run_all(h), 3);
    EXPECT_TRUE(h.outputs("imu").empty());
    EXPECT_EQ(h.outputs_as<Image>("left")[0]->mat.type(), CV_8UC3);
  }
  {
    auto h = make_stage(euroc_yaml(micro_params("cameras: false")), mav0);
    EXPECT_EQ(run_all(h), 29120);  // the whole log without cameras
    EXPECT_TRUE(h.outputs("left").empty());
  }
  {
    auto h = make_stage(euroc_yaml(micro_params("limit: 2, imu_span: all")), mav0);
    run_all(h);
    EXPECT_EQ(h.outputs("imu").size(), 29120u);  // past the last selected frame
    EXPECT_EQ(h.outputs("left").size(), 2u);
  }
}

// A small recording in the ASL layout: cam0 and cam1 rows at the given times (ns), 4x3 images,
// and an IMU log of `imu_rows`.
struct TinyRecording {
  ScratchDir dir;
  fs::path mav0() const { return dir / "mav0"; }
  void write_camera(const std::string& name, const std::vector<std::int64_t>& stamps) {
    fs::create_directories(mav0() / name / "data");
    std::string csv = "#timestamp [ns],filename\n";
    for (std::int64_t t : stamps) {
      csv += std::to_string(t) + "," + std::to_string(t) + ".png\r\n";  // as written on Windows, too
      EXPECT_TRUE(cv::imwrite((mav0() / name / "data" / (std::to_string(t) + ".png")).string(),
                                cv::Mat(3, 4, CV_8UC1, cv::Scalar(7))));
    }
    write_text(mav0() / name / "data.csv", csv);
  }
  void write_imu(const std::string& rows) {
    fs::create_directories(mav0() / "imu0");
    write_text(mav0() / "imu0" / "data.csv", "#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\n" + rows);
  }
};

constexpr std::int64_t kMs = 1'000'000;

TEST(Euroc, PairWithinToleranceIsStampedWithCam0sTimestamp) {
  TinyRecording rec;
  rec.write_camera("cam0", {100 * kMs, 150 * kMs});
  rec.write_camera("cam1", {100 * kMs + kMs / 2, 150 * kMs - kMs / 4});
  rec.write_imu("90000000,0,0,0,0,0,9.81\n100000000,1,0,0,0,0,9.81\n125000000,2,0,0,0,0,9.81\n160000000,3,0,0,0,0,9.81\n");
  auto h = make_stage(euroc_yaml("{folder: .}"), rec.dir.path());
  EXPECT_EQ(run_all(h), 3);  // 100 ms (pair + IMU), 125 ms (IMU), 150 ms (pair)
  EXPECT_EQ(stamps_of(h.outputs("right")), (std::vector<std::int64_t>{100 * kMs, 150 * kMs}));
  EXPECT_EQ(stamps_of(h.outputs("imu")), (std::vector<std::int64_t>{100 * kMs, 125 * kMs}));
  EXPECT_EQ(h.outputs_as<Image>("right")[0]->source, (rec.mav0() / "cam1/data/100500000.png").string());
}

TEST(Euroc, UnpairedFramesNameBothFiles) {
  {
    TinyRecording rec;  // cam1 2 ms late on the second frame
    rec.write_camera("cam0", {100 * kMs, 150 * kMs, 200 * kMs});
    rec.write_camera("cam1", {100 * kMs, 152 * kMs, 200 * kMs});
    auto h = make_stage(euroc_yaml("{folder: ., imu: false}"), rec.dir.path());
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find("cam0 frame " + (rec.mav0() / "cam0/data.csv").string() +
                           ":3 (150000000.png) has no cam1 partner: the nearest cam1 frame, " +
                           (rec.mav0() / "cam1/data.csv").string() + ":3 (152000000.png), is 2.000 ms away, "
                           "more than pair_tolerance_ms = 1"),
              std::string::npos)
        << message;
    auto looser = make_stage(euroc_yaml("{folder: ., imu: false, pair_tolerance_ms: 2.5}"), rec.dir.path());
    EXPECT_EQ(run_all(looser), 3);
  }
  {
    TinyRecording rec;  // cam1 lacks the middle frame
    rec.write_camera("cam0", {100 * kMs, 150 * kMs, 200 * kMs});
    rec.write_camera("cam1", {100 * kMs, 200 * kMs});
    auto h = make_stage(euroc_yaml("{folder: ., imu: false}"), rec.dir.path());
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find(":3 (150000000.png) has no cam1 partner"), std::string::npos) << message;
    EXPECT_NE(message.find("50.000 ms away"), std::string::npos) << message;
  }
  {
    TinyRecording rec;  // cam1 has an extra frame inside cam0's span
    rec.write_camera("cam0", {100 * kMs, 200 * kMs});
    rec.write_camera("cam1", {100 * kMs, 150 * kMs, 200 * kMs});
    auto h = make_stage(euroc_yaml("{folder: ., imu: false}"), rec.dir.path());
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find("cam1 frame " + (rec.mav0() / "cam1/data.csv").string() +
                           ":3 (150000000.png) has no cam0 partner"),
              std::string::npos)
        << message;
  }
  {
    TinyRecording rec;  // extra cam1 rows outside cam0's span (without images) are not replayed
    rec.write_camera("cam0", {100 * kMs, 150 * kMs});
    rec.write_camera("cam1", {100 * kMs, 150 * kMs});
    write_text(rec.mav0() / "cam1/data.csv",
               read_text(rec.mav0() / "cam1/data.csv") + "50000000,50000000.png\n");
    auto bad_order = make_stage(euroc_yaml("{folder: ., imu: false}"), rec.dir.path());
    EXPECT_NE(error_of([&] { bad_order.run_frame(); })
                  .find((rec.mav0() / "cam1/data.csv").string() + ":4: timestamp 0.050000000 s is before that of line 3"),
              std::string::npos);
    rec.write_camera("cam1", {100 * kMs, 150 * kMs});
    write_text(rec.mav0() / "cam1/data.csv",
               read_text(rec.mav0() / "cam1/data.csv") + "200000000,200000000.png\n250000000,250000000.png\n");
    auto h = make_stage(euroc_yaml("{folder: ., imu: false}"), rec.dir.path());
    EXPECT_EQ(run_all(h), 2);
    h.close();
    EXPECT_EQ(h.metrics().values.at("cam1_unpaired_count"), 2);
  }
}

TEST(Euroc, FileErrorsNameFileAndLine) {
  {
    TinyRecording rec;
    rec.write_camera("cam0", {100 * kMs, 150 * kMs});
    rec.write_camera("cam1", {100 * kMs, 150 * kMs});
    fs::remove(rec.mav0() / "cam1/data/150000000.png");
    auto h = make_stage(euroc_yaml("{folder: ., imu: false}"), rec.dir.path());
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find((rec.mav0() / "cam1/data.csv").string() + ":3: the listed file '" +
                           (rec.mav0() / "cam1/data/150000000.png").string() + "' does not exist"),
              std::string::npos)
        << message;
  }
  {
    TinyRecording rec;
    rec.write_camera("cam0", {100 * kMs, 150 * kMs});
    write_text(rec.mav0() / "cam0/data.csv", "#timestamp [ns],filename\n100000000,100000000.png\n100000000,150000000.png\n");
    auto h = make_stage(euroc_yaml("{folder: ., stereo: false, imu: false}"), rec.dir.path());
    EXPECT_NE(error_of([&] { h.run_frame(); }).find("cam0/data.csv:3: timestamp 0.100000000 s repeats that of line 2"),
              std::string::npos);
  }
  {
    TinyRecording rec;
    rec.write_camera("cam0", {100 * kMs});
    write_text(rec.mav0() / "cam0/data/100000000.png", "not a png");
    auto h = make_stage(euroc_yaml("{folder: ., stereo: false, imu: false}"), rec.dir.path());
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find("frame 0: '" + (rec.mav0() / "cam0/data/100000000.png").string() + "' is not a readable image"),
              std::string::npos)
        << message;
  }
  {
    TinyRecording rec;
    rec.write_imu("100,0,0,0,0,0,9.81\n200,0,0,0,0,0\n");
    auto h = make_stage(euroc_yaml("{folder: ., cameras: false}"), rec.dir.path());
    EXPECT_TRUE(h.run_frame());
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find((rec.mav0() / "imu0/data.csv").string() + ":3: the row has 6 field(s)"), std::string::npos)
        << message;
  }
  {
    ScratchDir empty;
    auto h = make_stage(euroc_yaml("{folder: .}"), empty.path());
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find("is no EuRoC/ASL recording: it holds neither mav0/ nor cam0/ or imu0/"), std::string::npos)
        << message;
  }
  {
    TinyRecording rec;
    rec.write_camera("cam0", {100 * kMs});
    auto h = make_stage(euroc_yaml("{folder: ., imu: false}"), rec.dir.path());  // no cam1
    EXPECT_NE(error_of([&] { h.run_frame(); }).find((rec.mav0() / "cam1/data.csv").string() + "' does not exist"),
              std::string::npos);
    auto past = make_stage(euroc_yaml("{folder: ., stereo: false, imu: false, start: 1}"), rec.dir.path());
    EXPECT_NE(error_of([&] { past.run_frame(); }).find("start = 1 skips all 1 frame(s)"), std::string::npos);
  }
}

TEST(Euroc, BadParametersAreRefusedNamingTheKey) {
  ScratchDir dir;
  for (const auto& [params, expected] : std::vector<std::pair<std::string, std::string>>{
           {"{folder: ., cameras: false, imu: false}", "nothing to replay"},
           {"{folder: ., cameras: false, start: 3}", "start selects camera frames"},
           {"{folder: ., cameras: false, limit: 3}", "limit selects camera frames"},
           {"{folder: ., pair_tolerance_ms: -1}", "pair_tolerance_ms"},
           {"{folder: ., imu_span: some}", "imu_span"},
           {"{folder: ., grayscale: true}", "grayscale"},
           {"{}", "folder"}}) {
    SCOPED_TRACE(params);
    // An init-capture: clang 14 (the sanitizer build's compiler) cannot capture a structured binding.
    const std::string message = error_of([&, &params = params] { make_stage(euroc_yaml(params), dir.path()); });
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
}

}  // namespace
