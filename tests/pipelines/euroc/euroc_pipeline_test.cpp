// pipelines/euroc/stereo-imu.yaml through the visionpipe CLI on the shared EuRoC V1_01 micro set
// (skipped, visibly, without it): a timed pipeline with three streams at their own rates.
//  - every one of the 95 images is rectified and matched, and finds its IMU samples: the `between`
//    input is matched 95 times, never unmatched (the first image's batch holds only the sample at
//    its own timestamp, every later one the ten since the previous image);
//  - the attitude's tilt (roll and pitch error) against OpenVINS' vicon2gt truth (20 Hz), which the
//    executor interpolates to each image: 94 attitudes (the first image's batch of one sample is too
//    few to initialise), all matched. Measured: tilt 4.56 deg max, 3.38 deg rms. The filter does not
//    know the gyro's bias (0.077 rad/s on this sequence): held against the accelerometer with the
//    1 s time constant it leaves bias x tau = 4.4 deg of tilt, plus ~0.4 deg from the accelerometer's
//    bias. The bound, 5.5 deg, is that plus a margin; a wrong axis or frame convention gives tens of
//    degrees (the rig is pitched -68 deg).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include <nlohmann/json.hpp>

#include "../../core/cli/process.hpp"
#include "../../plugins/stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::cli_test::ProcessResult;
using visionpipe::cli_test::run_process;

fs::path shared_data() {
  if (const char* env = std::getenv("VISIONPIPE_DATA"); env && *env) return env;
  return fs::path(VISIONPIPE_SOURCE_DIR) / ".." / "shared" / "data";
}

}  // namespace

TEST(EurocPipeline, StereoAndImuAtTheirOwnRatesEveryImageMatched) {
  const fs::path set = shared_data() / "euroc-v1_01-micro";
  if (!fs::is_directory(set / "mav0")) GTEST_SKIP() << "no EuRoC micro set at " << set << " (set VISIONPIPE_DATA)";
  ScratchDir dir;
  const fs::path pipeline = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "euroc" / "stereo-imu.yaml";
  const ProcessResult r = run_process(
      VISIONPIPE_CLI,
      {"--var", "data=" + shared_data().string(), "run", pipeline.string(), "--output", (dir / "out").string()},
      std::chrono::seconds(300));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Nothing went unmatched or was dropped, so run printed no stream warning.
  EXPECT_EQ(r.err.find("found no"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("dropped"), std::string::npos) << r.err;

  std::ifstream in(dir / "out" / "metrics.json");
  const auto m = nlohmann::json::parse(in);
  EXPECT_EQ(m.at("attitude").at("imu_matched_count").get<double>(), 95);
  EXPECT_EQ(m.at("attitude").at("imu_unmatched_count").get<double>(), 0);
  EXPECT_EQ(m.at("attitude").at("attitudes_count").get<double>(), 94);
  EXPECT_EQ(m.at("attitude_error").at("truth_matched_count").get<double>(), 94);
  EXPECT_EQ(m.at("attitude_error").at("truth_unmatched_count").get<double>(), 0);
  EXPECT_EQ(m.at("attitude_error").at("matched_count").get<double>(), 94);
  EXPECT_LT(m.at("attitude_error").at("tilt_max_deg").get<double>(), 5.5);

  std::ifstream timing_file(dir / "out" / "timing.json");
  const auto timing = nlohmann::json::parse(timing_file);
  for (const auto& stage : timing.at("stages")) {
    if (stage.at("node") == "disparity" || stage.at("node") == "rectify" || stage.at("node") == "attitude")
      EXPECT_EQ(stage.at("frames").get<int>(), 95) << stage.at("node");
    if (stage.at("node") == "euroc") EXPECT_EQ(stage.at("frames").get<int>(), 941);  // IMU steps, images among them
  }
}
