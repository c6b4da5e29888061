// imu.attitude on synthetic 200 Hz samples whose attitude is known: a tilted IMU at rest, constant
// rotation rates, a gyro bias, an acceleration the filter must not mistake for tilt.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include <visionpipe/frames.hpp>

#include "../stage_test_support.hpp"

using visionpipe::ImuSample;
using visionpipe::Metrics;
using visionpipe::Packet;
using vp_test::error_of;
using vp_test::make_stage;
using vp_test::ScratchDir;

namespace {

constexpr double kG = 9.80665;
constexpr std::int64_t kImuPeriodNs = 5'000'000;  // 200 Hz
constexpr int kSamplesPerTrigger = 10;            // 20 Hz triggers
constexpr double kDeg = M_PI / 180.0;

// What an IMU at rest with this roll and pitch (Z-Y-X) measures: R^T (0, 0, g).
cv::Vec3d force_at_rest(double roll, double pitch) {
  return kG * cv::Vec3d(-std::sin(pitch), std::sin(roll) * std::cos(pitch), std::cos(roll) * std::cos(pitch));
}

ImuSample sample(const cv::Vec3d& rate, const cv::Vec3d& force) {
  ImuSample s;
  s.angular_velocity = rate;
  s.linear_acceleration = force;
  s.frame = "imu";
  return s;
}

// Runs `seconds` of samples (sample k at k * 5 ms, made by `make`), a trigger after every tenth.
visionpipe::testing::StageHarness run(const std::string& params, double seconds,
                                      const std::function<ImuSample(double t)>& make, const ScratchDir& dir) {
  auto h = make_stage("stage: imu.attitude\nparams: " + params + "\n", dir.path());
  const int samples = static_cast<int>(std::lround(seconds * 200));
  for (int k = 0; k < samples; ++k) {
    const std::int64_t t = k * kImuPeriodNs;
    h.push("imu", Packet::make(make(static_cast<double>(t) * 1e-9), 0, t));
    if ((k + 1) % kSamplesPerTrigger == 0) {
      h.push("at", Packet::make(Metrics{}, 0, t));
      h.run_frame();
    }
  }
  h.close();
  return h;
}

const ImuSample& last_attitude(const visionpipe::testing::StageHarness& h) {
  return *h.outputs_as<ImuSample>("attitude").back();
}

}  // namespace

TEST(ImuAttitude, StaticTiltGivesRollAndPitch) {
  ScratchDir dir;
  for (const auto& [roll, pitch] : {std::pair{10.0, -20.0}, {-35.0, 5.0}, {0.0, 0.0}, {170.0, 60.0}}) {
    SCOPED_TRACE(testing::Message() << "roll " << roll << " pitch " << pitch);
    const cv::Vec3d f = force_at_rest(roll * kDeg, pitch * kDeg);
    auto h = run("{initial_yaw_deg: 30}", 1.0, [&](double) { return sample({0, 0, 0}, f); }, dir);
    const auto attitudes = h.outputs_as<ImuSample>("attitude");
    ASSERT_EQ(attitudes.size(), 20u);  // initialised by the first trigger's ten samples
    for (const auto& a : attitudes) {
      EXPECT_NEAR(a->roll / kDeg, roll, 0.01);
      EXPECT_NEAR(a->pitch / kDeg, pitch, 0.01);
      EXPECT_NEAR(a->yaw / kDeg, 30.0, 0.01);
      EXPECT_EQ(a->frame, "imu");
    }
    const auto orientation = h.outputs_as<visionpipe::RigidTransform>("orientation").back();
    EXPECT_EQ(orientation->from_frame, "imu");
    EXPECT_EQ(orientation->to_frame, "world");
    // The orientation takes the measured "up" onto the world's z axis.
    const cv::Vec3d up = orientation->rotation * (f * (1.0 / kG));
    EXPECT_NEAR(up[2], 1.0, 1e-9);
    const auto m = h.metrics().values;
    EXPECT_DOUBLE_EQ(m.at("samples_count"), 200);
    EXPECT_DOUBLE_EQ(m.at("attitudes_count"), 20);
    EXPECT_DOUBLE_EQ(m.at("accel_rejected_count"), 0);
  }
}

// planar: the orientation output keeps the yaw of a tilted IMU and drops its roll and pitch (a
// robot taken as level); the attitude output still reports the tilt.
TEST(ImuAttitude, PlanarOrientationKeepsOnlyTheYaw) {
  ScratchDir dir;
  const cv::Vec3d f = force_at_rest(8 * kDeg, -5 * kDeg);
  auto h = run("{initial_yaw_deg: 40, planar: true}", 0.5, [&](double) { return sample({0, 0, 0}, f); }, dir);
  const auto orientation = h.outputs_as<visionpipe::RigidTransform>("orientation").back();
  const cv::Matx33d expected = visionpipe::rotation_from_rpy(0, 0, 40 * kDeg);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(orientation->rotation.val[k], expected.val[k], 1e-9) << k;
  EXPECT_NEAR(last_attitude(h).roll / kDeg, 8.0, 0.01) << "the tilt is still measured and reported";
  auto full = run("{initial_yaw_deg: 40}", 0.5, [&](double) { return sample({0, 0, 0}, f); }, dir);
  EXPECT_LT(full.outputs_as<visionpipe::RigidTransform>("orientation").back()->rotation(2, 2), std::cos(7 * kDeg));
}

TEST(ImuAttitude, ConstantYawRateIntegrates) {
  ScratchDir dir;
  // 0.5 rad/s about the vertical for 2 s; the first sample initialises, 399 steps of 5 ms follow.
  auto h = run("{init_samples: 1}", 2.0, [](double) { return sample({0, 0, 0.5}, {0, 0, kG}); }, dir);
  const ImuSample& a = last_attitude(h);
  const double seconds = 0.005 * (400 - 1);  // between the first and the last sample
  EXPECT_NEAR(a.yaw, 0.5 * seconds, 1e-9);
  EXPECT_NEAR(a.roll, 0.0, 1e-12);
  EXPECT_NEAR(a.pitch, 0.0, 1e-12);
  EXPECT_NEAR(a.angular_velocity[2], 0.5, 1e-15);
}

TEST(ImuAttitude, ConstantRollRateAgreesWithTheAccelerometer) {
  ScratchDir dir;
  // Rolling at 0.2 rad/s from level; the accelerometer sees gravity turn accordingly.
  const double rate = 0.2;
  auto h = run("{init_samples: 1}", 2.0, [&](double t) { return sample({rate, 0, 0}, force_at_rest(rate * t, 0)); },
               dir);
  const ImuSample& a = last_attitude(h);
  EXPECT_NEAR(a.roll, rate * 0.005 * 399, 1e-9);
  EXPECT_NEAR(a.pitch, 0.0, 1e-9);
  EXPECT_NEAR(a.yaw, 0.0, 1e-9);
}

// A level IMU at rest whose gyro reads a bias b. Roll (about x) is held by the accelerometer at the
// steady state of e <- (1 - a)(e + b dt) with a = dt / (tau + dt): e = b dt (1 - a) / a = b tau
// (the slow yaw drift turns that error a little out of the roll axis: 4e-4 of it); yaw is not
// observable and drifts at b_z. Told the bias, the filter drifts nowhere.
TEST(ImuAttitude, GyroBiasDriftsYawButNotTilt) {
  ScratchDir dir;
  const cv::Vec3d bias(0.01, 0, 0.02);
  const auto biased = [&](double) { return sample(bias, {0, 0, kG}); };
  auto h = run("{init_samples: 1, time_constant_s: 1}", 20.0, biased, dir);
  const ImuSample& a = last_attitude(h);
  EXPECT_NEAR(a.roll, bias[0] * 1.0, 2e-5);  // 20 time constants: converged
  EXPECT_LT(std::abs(a.roll), bias[0] * 20 / 10);       // far below the 0.2 rad the gyro alone would give
  EXPECT_NEAR(a.yaw, bias[2] * 0.005 * 3999, 0.01 * bias[2] * 20);
  EXPECT_LT(std::abs(a.pitch), 1e-3);

  auto corrected = run("{init_samples: 1, gyro_bias: [0.01, 0, 0.02]}", 20.0, biased, dir);
  const ImuSample& c = last_attitude(corrected);
  EXPECT_NEAR(c.roll, 0.0, 1e-12);
  EXPECT_NEAR(c.pitch, 0.0, 1e-12);
  EXPECT_NEAR(c.yaw, 0.0, 1e-12);
  EXPECT_NEAR(c.angular_velocity[0], 0.0, 1e-15);
}

// A level IMU pushed forward at 5 m/s^2 for half a second: |f| = 11.0 m/s^2 is 1.2 from g, so the
// tilt is not corrected towards the false "up" the accelerometer shows.
TEST(ImuAttitude, AccelerationIsNotTakenForTilt) {
  ScratchDir dir;
  const auto pushed = [](double t) { return sample({0, 0, 0}, {t >= 0.5 && t < 1.0 ? 5.0 : 0.0, 0, kG}); };
  auto h = run("{init_samples: 1}", 1.0, pushed, dir);
  EXPECT_NEAR(last_attitude(h).pitch, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(h.metrics().values.at("accel_rejected_count"), 100);
  // Trusting every sample, the half second leans the estimate towards atan(5 / g) = -27 deg.
  auto trusting = run("{init_samples: 1, accel_tolerance: 100}", 1.0, pushed, dir);
  EXPECT_LT(last_attitude(trusting).pitch / kDeg, -5.0);
}

TEST(ImuAttitude, NothingBeforeInitialisation) {
  ScratchDir dir;
  auto h = make_stage("stage: imu.attitude\nparams: {init_samples: 15}\n", dir.path());
  const auto trigger = [&](int first, int count) {
    for (int k = first; k < first + count; ++k)
      h.push("imu", Packet::make(sample({0, 0, 0}, {0, 0, kG}), 0, k * kImuPeriodNs));
    h.push("at", Packet::make(Metrics{}, 0, (first + count) * kImuPeriodNs));
    h.run_frame();
  };
  trigger(0, 10);
  trigger(10, 0);  // a trigger with no samples since the previous one
  EXPECT_TRUE(h.outputs("attitude").empty());
  trigger(10, 10);
  EXPECT_EQ(h.outputs("attitude").size(), 1u);
  trigger(20, 0);  // initialised: an attitude even without new samples
  EXPECT_EQ(h.outputs("attitude").size(), 2u);
  h.close();
  const auto m = h.metrics().values;
  EXPECT_DOUBLE_EQ(m.at("uninitialised_count"), 2);
  EXPECT_DOUBLE_EQ(m.at("attitudes_count"), 2);
}

TEST(ImuAttitude, Errors) {
  ScratchDir dir;
  {
    auto h = make_stage("stage: imu.attitude\nparams: {init_samples: 1}\n", dir.path());
    h.push("imu", Packet::make(sample({0, 0, 0}, {0, 0, kG}), 0, 10 * kImuPeriodNs));
    h.push("imu", Packet::make(sample({0, 0, 0}, {0, 0, kG}), 0, 10 * kImuPeriodNs));
    h.push("at", Packet::make(Metrics{}, 0, 10 * kImuPeriodNs));
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find("is not after the previous one"), std::string::npos) << message;
  }
  {
    auto h = make_stage("stage: imu.attitude\nparams: {init_samples: 1}\n", dir.path());
    h.push("imu", Packet::make(sample({0, 0, 0}, {0, 0, 0}), 0, 0));
    h.push("at", Packet::make(Metrics{}, 0, 0));
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find("measures no gravity"), std::string::npos) << message;
  }
  {
    // A sample naming no sensor frame: its orientation would name none (an edge of no frame tree).
    auto h = make_stage("stage: imu.attitude\nparams: {init_samples: 1}\n", dir.path());
    ImuSample unnamed = sample({0, 0, 0}, {0, 0, kG});
    unnamed.frame.clear();
    h.push("imu", Packet::make(unnamed, 0, 0));
    h.push("at", Packet::make(Metrics{}, 0, 0));
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find("names no sensor frame"), std::string::npos) << message;
  }
  {
    // world_frame names the orientation's to_frame.
    auto h = make_stage("stage: imu.attitude\nparams: {init_samples: 1, world_frame: odom}\n", dir.path());
    h.push("imu", Packet::make(sample({0, 0, 0}, {0, 0, kG}), 0, 0));
    h.push("at", Packet::make(Metrics{}, 0, 0));
    h.run_frame();
    EXPECT_EQ(h.outputs_as<visionpipe::RigidTransform>("orientation").at(0)->to_frame, "odom");
  }
  for (const char* bad : {"{time_constant_s: 0}", "{gyro_bias: [0.1, 0.2]}", "{init_samples: 0}",
                          "{accel_tolerance: -1}", "{initial_yaw_deg: 200}", "{gravity: 0}", "{world_frame: ''}"}) {
    SCOPED_TRACE(bad);
    const std::string message = error_of([&] { make_stage(std::string("stage: imu.attitude\nparams: ") + bad + "\n", dir.path()); });
    const std::string key = std::string(bad).substr(1, std::string(bad).find(':') - 1);
    EXPECT_NE(message.find(key), std::string::npos) << message;
  }
}
