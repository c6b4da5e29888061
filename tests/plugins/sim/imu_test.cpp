// The simulated IMU between camera frames: against the analytic motion of a circle and against
// independent finite differences of the simulator's own poses, with an IMU mounted off the body
// origin, biases, and the scene keys that describe it.
#include <gtest/gtest.h>

#include <cmath>

#include "../stage_test_support.hpp"
#include "scene.hpp"
#include "sim_test_util.hpp"
#include "simulator.hpp"

namespace {

using namespace visionpipe::sim;
constexpr double kG = 9.80665;

// The rig's trajectory and the imu block inserted into the small stereo scene.
Scene scene_with(const std::string& rig_trajectory, const std::string& imu) {
  std::string rig = sim_test::stereo_rig(100, 32, 24);
  rig.insert(rig.find("  cameras:"), "  trajectory: " + rig_trajectory + "\n");
  return parse_scene("fps: 20\nframes: 40\nimu: " + imu + "\n" + rig, "imu-test.yaml");
}

cv::Vec3d vec(const Vec3& v) { return {v.x, v.y, v.z}; }

// The IMU's pose at time t (s): body pose then imu.pose.
Pose imu_pose(const Simulator& sim, double t) {
  return sim.poses_at(t * sim.scene().fps).body_to_world.compose(sim.scene().imu.pose);
}

// Rates and specific force by central differences of the poses with step h (not the simulator's 1 ms).
std::pair<cv::Vec3d, cv::Vec3d> differentiated(const Simulator& sim, double t, double h) {
  const Pose before = imu_pose(sim, t - h), now = imu_pose(sim, t), after = imu_pose(sim, t + h);
  const cv::Matx33d relative = to_cv(before.rotation).t() * to_cv(after.rotation);
  const cv::Vec3d rate = visionpipe::detail::rotation_log(relative) * (1.0 / (2 * h));
  const cv::Vec3d accel = (vec(after.translation) - 2.0 * vec(now.translation) + vec(before.translation)) * (1.0 / (h * h));
  const cv::Vec3d force = to_cv(now.rotation).t() * (accel + cv::Vec3d(0, 0, kG));
  return {rate, force};
}

}  // namespace

// A circle of radius 2 m once per 4 s, x along the motion: the gyro reads the turn rate about z, the
// accelerometer gravity plus the centripetal acceleration r w^2 towards the centre (body +y).
TEST(SimImu, CircleMatchesTheAnalyticMotion) {
  Scene scene = scene_with("{type: circle, center: [0, 0, 1], radius: 2, period_s: 4, facing: tangent}", "{rate_hz: 200}");
  const Simulator sim(std::move(scene), RenderSettings{});
  const double w = 2 * M_PI / 4;
  for (int j : {1, 7, 10, 133, 399}) {
    SCOPED_TRACE(j);
    const double t = j / 200.0;
    const visionpipe::ImuSample s = sim.imu_at(t * 20, static_cast<std::uint64_t>(j));
    EXPECT_EQ(s.frame, "body");
    EXPECT_NEAR(s.angular_velocity[0], 0.0, 1e-9);
    EXPECT_NEAR(s.angular_velocity[1], 0.0, 1e-9);
    EXPECT_NEAR(s.angular_velocity[2], w, 1e-9);
    // The 1 ms central difference's truncation, r w^4 h^2 / 12 = 1.0e-6 m/s^2, bounds the error.
    EXPECT_NEAR(s.linear_acceleration[0], 0.0, 2e-6);
    EXPECT_NEAR(s.linear_acceleration[1], 2 * w * w, 2e-6);
    EXPECT_NEAR(s.linear_acceleration[2], kG, 2e-6);
    EXPECT_NEAR(s.roll, 0.0, 1e-12);
    EXPECT_NEAR(s.pitch, 0.0, 1e-12);
    EXPECT_NEAR(std::remainder(s.yaw - (w * t + M_PI / 2), 2 * M_PI), 0.0, 1e-9);
  }
}

// An IMU 0.5 m ahead of the body origin, pitched 10 degrees, on a wobbling circle: whatever the
// motion, the samples are the differentiated pose of the IMU itself (steps of 1 ms and 0.1 ms agree
// to the 1 ms step's truncation: the wobble's 9 rad/s gives h^2/6 * 0.087 * 9^3 = 1e-5 on rates and
// a few 1e-5 m/s^2 on the lever arm's force).
TEST(SimImu, OffsetImuOnAWobblingCircleMatchesFiniteDifferences) {
  Scene scene = scene_with(
      "{type: circle, center: [0, 0, 1], radius: 1.5, period_s: 3, facing: center, "
      "wobble: {roll_deg: 5, pitch_deg: 3, yaw_deg: 2, period_s: 0.7}}",
      "{rate_hz: 200, pose: {position: [0.5, 0.1, 0], pitch_deg: 10}}");
  const Simulator sim(std::move(scene), RenderSettings{});
  for (int j : {3, 50, 201, 377}) {
    SCOPED_TRACE(j);
    const double t = j / 200.0;
    const visionpipe::ImuSample s = sim.imu_at(t * 20, static_cast<std::uint64_t>(j));
    EXPECT_EQ(s.frame, "imu");
    const auto [rate, force] = differentiated(sim, t, 1e-4);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(s.angular_velocity[k], rate[k], 1e-4) << k;
      EXPECT_NEAR(s.linear_acceleration[k], force[k], 1e-3) << k;
    }
  }
  // Off the body origin, the IMU sees more than the body's centripetal force: not the body's samples.
  Scene at_origin = scene_with(
      "{type: circle, center: [0, 0, 1], radius: 1.5, period_s: 3, facing: center, "
      "wobble: {roll_deg: 5, pitch_deg: 3, yaw_deg: 2, period_s: 0.7}}",
      "{rate_hz: 200}");
  const Simulator body(std::move(at_origin), RenderSettings{});
  EXPECT_GT(cv::norm(sim.imu_at(5, 50).linear_acceleration - body.imu_at(5, 50).linear_acceleration), 0.1);
}

// Waypoints move at constant velocity between corners: no acceleration there, exactly.
TEST(SimImu, WaypointSegmentsHaveNoAcceleration) {
  Scene scene = scene_with("{type: waypoints, points: [{position: [0, 0, 0], t: 0}, {position: [2, 1, 0], yaw_deg: 30, t: 2}]}",
                           "{rate_hz: 100}");
  const Simulator sim(std::move(scene), RenderSettings{});
  const visionpipe::ImuSample s = sim.imu_at(0.5 * 20, 50);
  const auto [rate, force] = differentiated(sim, 0.5, 1e-4);
  EXPECT_NEAR(s.angular_velocity[2], (30 * M_PI / 180) / 2, 1e-9);
  const cv::Vec3d up = to_cv(imu_pose(sim, 0.5).rotation).t() * cv::Vec3d(0, 0, kG);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(s.linear_acceleration[k], up[k], 1e-6) << k;
    EXPECT_NEAR(s.angular_velocity[k], rate[k], 1e-6) << k;
  }
}

TEST(SimImu, BiasesAreAddedAndNoiseIsSeeded) {
  const std::string circle = "{type: circle, center: [0, 0, 1], radius: 2, period_s: 4, facing: tangent}";
  const Simulator exact(scene_with(circle, "{rate_hz: 200}"), RenderSettings{});
  const Simulator biased(scene_with(circle, "{rate_hz: 200, gyro_bias: [0.01, -0.02, 0.03], accel_bias: [0.1, 0, -0.2]}"),
                         RenderSettings{});
  const auto a = exact.imu_at(3.0, 30), b = biased.imu_at(3.0, 30);
  EXPECT_NEAR(b.angular_velocity[0] - a.angular_velocity[0], 0.01, 1e-15);
  EXPECT_NEAR(b.angular_velocity[1] - a.angular_velocity[1], -0.02, 1e-15);
  EXPECT_NEAR(b.linear_acceleration[2] - a.linear_acceleration[2], -0.2, 1e-14);
  const Simulator noisy(scene_with(circle, "{rate_hz: 200, gyro_noise: 0.01}"), RenderSettings{});
  const Simulator again(scene_with(circle, "{rate_hz: 200, gyro_noise: 0.01}"), RenderSettings{});
  EXPECT_EQ(noisy.imu_at(3.0, 30).angular_velocity, again.imu_at(3.0, 30).angular_velocity);
  EXPECT_NE(noisy.imu_at(3.0, 30).angular_velocity, noisy.imu_at(3.0, 31).angular_velocity);
}

TEST(SimImu, BadImuKeysNameTheLine) {
  const auto message = [](const std::string& imu) {
    return vp_test::error_of([&] { scene_with("{type: waypoints, points: [[0, 0, 0]]}", imu); });
  };
  EXPECT_NE(message("{rate_hz: -5}").find("rate_hz"), std::string::npos);
  EXPECT_NE(message("{rate: 200}").find("imu-test.yaml:3"), std::string::npos) << message("{rate: 200}");
  EXPECT_NE(message("{gyro_bias: [1, 2]}").find("gyro_bias"), std::string::npos);
}

// sim.scene with imu.rate_hz: a timed source interleaving 20 Hz frames and 200 Hz samples.
TEST(SimImu, SceneStageEmitsTheImuAtItsOwnRate) {
  vp_test::ScratchDir dir;
  vp_test::write_text(dir / "scene.yaml", "fps: 20\nframes: 3\nimu: {rate_hz: 200}\n" + sim_test::stereo_rig(100, 32, 24));
  auto h = vp_test::make_stage("stage: sim.scene\nparams: {scene: scene.yaml}\n", dir.path());
  int calls = 0;
  while (h.run_frame()) ++calls;
  EXPECT_EQ(calls, 21) << "samples at 0, 5, ..., 100 ms; the frames at 0, 50, 100 ms coincide with three";
  const auto& imu = h.outputs("imu");
  ASSERT_EQ(imu.size(), 21u);
  for (size_t j = 0; j < imu.size(); ++j) EXPECT_EQ(imu[j].timestamp_ns(), static_cast<std::int64_t>(j) * 5'000'000);
  const auto& images = h.outputs("image.0");
  ASSERT_EQ(images.size(), 3u);
  EXPECT_EQ(images[2].timestamp_ns(), 100'000'000);
  EXPECT_EQ(h.outputs("rig_pose").size(), 3u);
  h.close();
  EXPECT_EQ(h.metrics().values.at("imu_samples_count"), 21);
}
