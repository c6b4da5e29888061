// The shipped pipelines/sim/*.yaml through the visionpipe CLI, as a user runs them.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "../stage_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using vp_test::ScratchDir;

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

CliRun cli(const std::string& args, const ScratchDir& dir) {
  const fs::path log = dir / "cli.log";
  const std::string command = std::string(VISIONPIPE_CLI) + " " + args + " --plugin-path " + VISIONPIPE_PLUGIN_DIR +
                              " > " + log.string() + " 2>&1 < /dev/null";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, vp_test::read_text(log)};
}

TEST(SimPipelines, AllValidate) {
  ScratchDir dir;
  for (const char* name : {"static_target_dataset", "panoramic_robot_dataset", "cooperative_robots_dataset",
                           "service_robot_dataset", "trajectory-imu"}) {
    const CliRun r = cli(std::string("validate ") + VISIONPIPE_SOURCE_DIR + "/pipelines/sim/" + name + ".yaml", dir);
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.output;
  }
}

TEST(SimPipelines, ServiceRobotDatasetRuns) {
  ScratchDir dir;
  const CliRun r = cli(std::string("run ") + VISIONPIPE_SOURCE_DIR + "/pipelines/sim/service_robot_dataset.yaml --frames 2 --output " +
                        dir.str(),
                    dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path data = dir / "service_robot";
  for (const char* file : {"dataset.json", "images/ceiling/000001.png", "images/head_left/000000.png",
                           "disparity/head_left_head_right/000001.pfm", "truth/000001.json"})
    EXPECT_TRUE(fs::exists(data / file)) << file;
  EXPECT_FALSE(fs::exists(data / "truth" / "000002.json")) << "--frames 2";
  const auto metrics = nlohmann::json::parse(vp_test::read_text(dir / "metrics.json"));
  EXPECT_EQ(metrics["scene"]["frames_count"], 2);
  EXPECT_EQ(metrics["save"]["frames_count"], 2);
  const auto dataset = nlohmann::json::parse(vp_test::read_text(data / "dataset.json"));
  EXPECT_EQ(dataset["cameras"].size(), 3u);
  EXPECT_EQ(dataset["cameras"][2]["mount"], "world");
}

TEST(SimPipelines, BadSceneFailsTheRunWithFileAndLine) {
  ScratchDir dir;
  vp_test::write_text(dir / "scene.yaml",
                      "rig:\n  cameras:\n    - {name: c, intrinsics: {fx: 10, fy: 10, cx: 3.5, cy: 3.5, width: 8, height: 8}}\n"
                      "objects:\n  - {name: ball, type: sphere, radius: -1}\n");
  vp_test::write_text(dir / "p.yaml",
                      "name: bad-scene\nnodes:\n  - id: scene\n    stage: sim.scene\n    params: {scene: scene.yaml}\n"
                      "  - id: save\n    stage: sim.dataset_writer\n    inputs: {truth: scene.truth}\n");
  const CliRun r = cli("run " + (dir / "p.yaml").string() + " --output " + (dir / "out").string(), dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find((dir / "scene.yaml").string() + ":5:40:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("radius must be positive, got -1"), std::string::npos) << r.output;
}

}  // namespace

// pipelines/sim/trajectory-imu.yaml: 20 Hz stereo and a 200 Hz exact IMU from one timed sim.scene,
// ten samples per image into imu.attitude (policy between), its orientation scored against the exact
// body pose. The gyro is exact, so what is left is the accelerometer's view of "up": the circle's
// centripetal r w^2 = 1.2 (2 pi / 20)^2 = 0.1184 m/s^2 tilts it by atan(0.1184 / 9.80665) = 0.692 deg,
// the tilt the filter starts with (levelled from the first sample) and keeps. Yaw starts at the
// pipeline's 180 deg, but the wobble already turns the rig by 4 sin(4.2) = -3.486 deg at t = 0: the
// rotation error is that offset and the tilt together, hypot(3.486, 0.692) = 3.554 deg.
TEST(SimPipelines, TrajectoryImuAttitudeAgainstExactTruth) {
  ScratchDir dir;
  const CliRun r = cli(std::string("run ") + VISIONPIPE_SOURCE_DIR + "/pipelines/sim/trajectory-imu.yaml --output " + dir.str(), dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto metrics = nlohmann::json::parse(vp_test::read_text(dir / "metrics.json"));
  const auto& scene = metrics["scene"];
  EXPECT_EQ(scene["frames_count"], 80);
  EXPECT_EQ(scene["imu_samples_count"], 791) << "0 to 3.95 s at 200 Hz";
  const auto& attitude = metrics["attitude"];
  EXPECT_EQ(attitude["attitudes_count"], 80);
  EXPECT_EQ(attitude["samples_count"], 791);
  EXPECT_EQ(attitude["imu_matched_count"], 80) << "one batch per image";
  EXPECT_EQ(attitude["accel_rejected_count"], 0) << "|f| stays within 1 m/s^2 of g";
  const auto& error = metrics["attitude_error"];
  EXPECT_EQ(error["matched_count"], 80);
  EXPECT_EQ(error["truth_unmatched_count"], 0);
  const double tilt = std::atan(1.2 * std::pow(2 * M_PI / 20, 2) / 9.80665) * 180 / M_PI;
  EXPECT_LT(error["tilt_max_deg"].get<double>(), tilt + 0.005);
  EXPECT_GT(error["tilt_rmse_deg"].get<double>(), tilt - 0.05);
  EXPECT_NEAR(error["ate_rot_max_deg"].get<double>(), std::hypot(4 * std::sin(4.2), tilt), 0.02);
  // Between two images the filter turns as the exact gyro says, bar 50 ms of accelerometer pull.
  EXPECT_LT(error["rpe_rot_rmse_deg"].get<double>(), 0.02);
  EXPECT_TRUE(fs::exists(dir / "attitude_errors.csv"));
}
