// sim.odometry through the one-stage harness, on the service-robot scene: timestamps at its rate up
// to the scene's last frame; without noise the odometry is the true motion from the start; a scale
// error stretches it by exactly that much; the noise is seeded; parameter and file errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <visionpipe/types.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Metrics;
using visionpipe::RigidTransform;

const std::string kScene = std::string(VISIONPIPE_SOURCE_DIR) + "/share/scenes/service_robot.yaml";

struct OdometryRun {
  std::vector<RigidTransform> poses;
  std::vector<std::int64_t> timestamps;
  Metrics metrics;
};

OdometryRun run(const std::string& params) {
  ScratchDir dir;
  auto h = make_stage("stage: sim.odometry\nparams: {scene: \"" + kScene + "\", " + params + "}\n", dir.path());
  while (h.run_frame()) {
  }
  OdometryRun r;
  for (const auto& p : h.outputs("pose")) {
    r.poses.push_back(*p.as<RigidTransform>());
    r.timestamps.push_back(p.timestamp_ns());
  }
  h.close();
  r.metrics = h.metrics();
  return r;
}

}  // namespace

TEST(SimOdometry, WithoutNoiseItIsTheTrueMotionFromTheStart) {
  const OdometryRun r = run("rate_hz: 50, scale_error: 0, distance_noise: 0, yaw_noise_deg_per_m: 0");
  // 50 frames at 10 fps end at 4.9 s: samples 0 .. 245, 20 ms apart.
  ASSERT_EQ(r.poses.size(), 246u);
  EXPECT_EQ(r.timestamps[1], 20'000'000);
  EXPECT_EQ(r.timestamps.back(), 4'900'000'000);
  EXPECT_EQ(r.poses[0].from_frame, "body");
  EXPECT_EQ(r.poses[0].to_frame, "odom");
  EXPECT_EQ(r.poses[0].translation, cv::Vec3d(0, 0, 0));
  // The scene drives from (1, 1) at yaw 30 deg to (2.2, 2.0) at yaw 0 by t = 4 s: in the start's
  // body frame that is forward cos30 * 1.2 + sin30 * 1.0, left -sin30 * 1.2 + cos30 * 1.0, turn -30.
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  const RigidTransform& last = r.poses.back();
  EXPECT_NEAR(last.translation[0], c * 1.2 + s * 1.0, 1e-9);
  EXPECT_NEAR(last.translation[1], -s * 1.2 + c * 1.0, 1e-9);
  EXPECT_NEAR(std::atan2(last.rotation(1, 0), last.rotation(0, 0)), -M_PI / 6, 1e-9);
  EXPECT_NEAR(r.metrics.values.at("final_drift_mm"), 0, 1e-6);
  EXPECT_GE(r.metrics.values.at("distance_m"), std::hypot(1.2, 1.0) - 1e-9);
}

TEST(SimOdometry, AScaleErrorStretchesTheDisplacementAndTheNoiseIsSeeded) {
  const OdometryRun scaled = run("scale_error: 0.02, distance_noise: 0, yaw_noise_deg_per_m: 0");
  // Every step 2 % long, turned by the true heading: the displacement is 2 % long.
  EXPECT_NEAR(scaled.metrics.values.at("final_drift_mm"), 20 * std::hypot(1.2, 1.0), 1e-6);
  const OdometryRun a = run("seed: 3"), b = run("seed: 3"), other = run("seed: 4");
  ASSERT_EQ(a.poses.size(), b.poses.size());
  EXPECT_EQ(a.poses.back().translation, b.poses.back().translation);
  EXPECT_NE(a.poses.back().translation, other.poses.back().translation);
  // A robot standing still reads no motion: the scene holds its last pose from 4 s on.
  EXPECT_EQ(a.poses[210].translation, a.poses.back().translation);
}

// A random start (start_jitter_m, start_yaw_jitter_deg) is drawn from the seed as sim.scene draws
// it: given the same seed, the noise-free odometry's displacement is the rendered robot's, from its
// rig_pose at the first frame to the last; without the jitter it is not.
TEST(SimOdometry, ARandomStartIsTheSceneStageOneForTheSameSeed) {
  const std::string jitter = "start_jitter_m: [0.6, 0.8, 0], start_yaw_jitter_deg: 30";
  ScratchDir dir;
  auto scene = make_stage("stage: sim.scene\nparams: {scene: \"" + kScene + "\", seed: 7, " + jitter + "}\n", dir.path());
  while (scene.run_frame()) {
  }
  const auto poses = scene.outputs_as<RigidTransform>("rig_pose");
  ASSERT_EQ(poses.size(), 50u);
  const RigidTransform moved = poses.front()->inverse().compose(*poses.back());  // last in the first's frame
  const std::string exact = "scale_error: 0, distance_noise: 0, yaw_noise_deg_per_m: 0, seed: 7, ";
  const RigidTransform odometry = run(exact + jitter).poses.back();
  EXPECT_NEAR(odometry.translation[0], moved.translation[0], 1e-9);
  EXPECT_NEAR(odometry.translation[1], moved.translation[1], 1e-9);
  EXPECT_NEAR(std::atan2(odometry.rotation(1, 0), odometry.rotation(0, 0)),
              std::atan2(moved.rotation(1, 0), moved.rotation(0, 0)), 1e-9);
  const RigidTransform fixed_start = run(exact.substr(0, exact.size() - 2)).poses.back();
  EXPECT_GT(cv::norm(fixed_start.translation - odometry.translation), 0.01) << "the jitter moved the start";
}

TEST(SimOdometry, BadParametersAndFilesAreRefused) {
  ScratchDir dir;
  for (const auto& [params, key] : std::vector<std::pair<std::string, std::string>>{
           {"{}", "scene"},
           {"{scene: \"" + kScene + "\", rate_hz: 0}", "rate_hz"},
           {"{scene: \"" + kScene + "\", scale_error: 0.9}", "scale_error"},
           {"{scene: \"" + kScene + "\", frame: \"\"}", "frame"},
       }) {
    SCOPED_TRACE(params);
    // An init-capture: clang 14 (the sanitizer build) cannot capture a structured binding.
    const std::string m =
        error_of([&, yaml = "stage: sim.odometry\nparams: " + params + "\n"] { make_stage(yaml, dir.path()); });
    EXPECT_NE(m.find(key), std::string::npos) << m;
  }
  const std::string m = error_of([&] {
    auto h = make_stage("stage: sim.odometry\nparams: {scene: nowhere.yaml}\n", dir.path());
    h.run_frame();
  });
  EXPECT_NE(m.find("nowhere.yaml"), std::string::npos) << m;
}
