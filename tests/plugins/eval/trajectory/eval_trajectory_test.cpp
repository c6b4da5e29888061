// eval.trajectory on trajectories whose errors are known by construction: a helix moved by a known
// rigid motion or similarity (recovered exactly by the matching alignment, not by the others), and
// noise of a known size.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "../../stage_test_support.hpp"

using visionpipe::Packet;
using visionpipe::RigidTransform;
using vp_test::error_of;
using vp_test::make_stage;
using vp_test::ScratchDir;

namespace {

constexpr int kPoses = 40;
constexpr std::int64_t kPeriodNs = 50'000'000;  // 20 Hz

RigidTransform pose(const cv::Matx33d& rotation, const cv::Vec3d& translation) {
  return {rotation, translation, "body", "world"};
}

// A helix that turns and rolls: positions spread in 3-D, so every alignment is determined.
std::vector<RigidTransform> helix() {
  std::vector<RigidTransform> out;
  for (int i = 0; i < kPoses; ++i) {
    const double a = 0.3 * i;
    const cv::Matx33d r = visionpipe::detail::rotation_exp({0, 0, a}) *
                          visionpipe::detail::rotation_exp({0.1 * std::sin(i), 0, 0});
    out.push_back(pose(r, {std::cos(a), std::sin(a), 0.05 * i}));
  }
  return out;
}

// The similarity x -> scale * R x + t applied to a pose (world moved, body unchanged).
RigidTransform moved(const RigidTransform& p, double scale) {
  const cv::Matx33d r = visionpipe::detail::rotation_exp({0.2, -0.4, 0.9});
  const cv::Vec3d t(1.0, -2.0, 0.5);
  return pose(r * p.rotation, scale * (r * p.translation) + t);
}

visionpipe::Metrics run(const std::string& params, const std::vector<RigidTransform>& estimate,
                        const std::vector<RigidTransform>& truth, const ScratchDir& dir) {
  auto h = make_stage("stage: eval.trajectory\nparams: " + params + "\n", dir.path());
  for (size_t i = 0; i < estimate.size(); ++i) {
    const std::int64_t t = static_cast<std::int64_t>(i) * kPeriodNs;
    h.push("estimate", Packet::make(estimate[i], i, t));
    h.push("truth", Packet::make(truth[i], i, t));
    h.run_frame();
  }
  h.close();
  return h.metrics();
}

}  // namespace

TEST(EvalTrajectory, RigidMotionIsRecoveredBySe3AndSim3NotByNone) {
  ScratchDir dir;
  const auto truth = helix();
  std::vector<RigidTransform> estimate;
  for (const auto& p : truth) estimate.push_back(moved(p, 1.0));

  for (const char* alignment : {"se3", "sim3"}) {
    SCOPED_TRACE(alignment);
    const auto m = run(std::string("{alignment: ") + alignment + "}", estimate, truth, dir).values;
    EXPECT_DOUBLE_EQ(m.at("matched_count"), kPoses);
    EXPECT_LT(m.at("ate_rmse_m"), 1e-9);
    EXPECT_LT(m.at("ate_max_m"), 1e-9);
    EXPECT_LT(m.at("ate_rot_max_deg"), 1e-6);
    EXPECT_LT(m.at("tilt_max_deg"), 1e-6);
    EXPECT_NEAR(m.at("alignment_scale"), 1.0, 1e-12);
    EXPECT_LT(m.at("rpe_trans_rmse_m"), 1e-9);
    EXPECT_LT(m.at("rpe_rot_rmse_deg"), 1e-6);
    EXPECT_DOUBLE_EQ(m.at("rpe_pairs_count"), kPoses - 1);
  }
  const auto none = run("{alignment: none}", estimate, truth, dir).values;
  EXPECT_GT(none.at("ate_rmse_m"), 1.0);  // the translation alone moves every pose by |t| = 2.29 m and more
  EXPECT_NEAR(none.at("ate_rot_max_deg"), cv::norm(cv::Vec3d(0.2, -0.4, 0.9)) * 180 / M_PI, 1e-9);  // the world's turn
  // A rigid motion of the world does not change relative motions: the RPE sees no error even unaligned.
  EXPECT_LT(none.at("rpe_trans_rmse_m"), 1e-9);
  EXPECT_LT(none.at("rpe_rot_rmse_deg"), 1e-6);
}

TEST(EvalTrajectory, SimilarityIsRecoveredBySim3Only) {
  ScratchDir dir;
  const auto truth = helix();
  std::vector<RigidTransform> estimate;
  for (const auto& p : truth) estimate.push_back(moved(p, 2.5));

  const auto sim3 = run("{alignment: sim3}", estimate, truth, dir).values;
  EXPECT_LT(sim3.at("ate_rmse_m"), 1e-9);
  EXPECT_NEAR(sim3.at("alignment_scale"), 1.0 / 2.5, 1e-12);
  EXPECT_LT(sim3.at("rpe_trans_rmse_m"), 1e-9);
  EXPECT_LT(sim3.at("rpe_rot_rmse_deg"), 1e-6);

  const auto se3 = run("{alignment: se3}", estimate, truth, dir).values;
  EXPECT_GT(se3.at("ate_rmse_m"), 0.1);  // a 2.5x larger helix cannot be laid onto the true one rigidly
  EXPECT_DOUBLE_EQ(se3.at("alignment_scale"), 1.0);
  // The relative translations are 2.5x too long: RPE = 1.5 |true step|, a step being about 0.3 m.
  EXPECT_GT(se3.at("rpe_trans_rmse_m"), 0.3);
}

// Alternating +-1 cm along x, orientations exact: every ATE is 1 cm; consecutive errors differ by
// 2 cm (RPE, delta 1), errors two apart are equal (RPE 0, delta 2).
TEST(EvalTrajectory, NoiseOfKnownSize) {
  ScratchDir dir;
  std::vector<RigidTransform> truth, estimate;
  for (int i = 0; i < 21; ++i) {
    truth.push_back(pose(cv::Matx33d::eye(), {0.1 * i, 0.02 * i * i, 0}));
    estimate.push_back(pose(cv::Matx33d::eye(), truth.back().translation + cv::Vec3d(i % 2 ? 0.01 : -0.01, 0, 0)));
  }
  const auto m = run("{alignment: none, output_path: errors.csv}", estimate, truth, dir).values;
  for (const char* name : {"ate_rmse_m", "ate_mean_m", "ate_median_m", "ate_min_m", "ate_max_m"})
    EXPECT_NEAR(m.at(name), 0.01, 1e-12) << name;
  EXPECT_NEAR(m.at("ate_std_m"), 0.0, 1e-8);
  EXPECT_NEAR(m.at("rpe_trans_rmse_m"), 0.02, 1e-12);
  EXPECT_NEAR(m.at("rpe_trans_max_m"), 0.02, 1e-12);
  EXPECT_DOUBLE_EQ(m.at("rpe_rot_rmse_deg"), 0.0);

  const auto two = run("{alignment: none, delta: 2}", estimate, truth, dir).values;
  EXPECT_NEAR(two.at("rpe_trans_rmse_m"), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(two.at("rpe_pairs_count"), 19);

  // The per-pose CSV: a header, one row per pose, the last without an RPE pair; nothing else left.
  const std::string csv = vp_test::read_text(dir / "errors.csv");
  EXPECT_EQ(csv.rfind("frame_index,timestamp_ns,x_m,y_m,z_m,truth_x_m,truth_y_m,truth_z_m,ate_m,ate_rot_deg,tilt_deg,"
                      "rpe_trans_m,rpe_rot_deg\n",
                      0),
            0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 22);
  EXPECT_NE(csv.find("\n1,50000000,0.11"), std::string::npos) << csv;  // frame, timestamp, aligned x
  EXPECT_EQ(csv.substr(csv.size() - 3), ",,\n") << csv;  // the last pose starts no pair
  EXPECT_EQ(vp_test::entries(dir.path()), std::vector<std::string>{"errors.csv"});
}

// A constant extra turn of 0.5 degrees per pose about z, about which the truth also turns: every
// pair's relative rotation is off by exactly 0.5 degrees.
TEST(EvalTrajectory, RotationDriftOfKnownRate) {
  ScratchDir dir;
  std::vector<RigidTransform> truth, estimate;
  const double drift = 0.5 * M_PI / 180.0;
  for (int i = 0; i < 10; ++i) {
    truth.push_back(pose(visionpipe::detail::rotation_exp({0, 0, 0.2 * i}), {0, 0, 0}));
    estimate.push_back(pose(truth.back().rotation * visionpipe::detail::rotation_exp({0, 0, drift * i}), {0, 0, 0}));
  }
  const auto m = run("{alignment: none}", estimate, truth, dir).values;
  EXPECT_NEAR(m.at("rpe_rot_rmse_deg"), 0.5, 1e-9);
  EXPECT_NEAR(m.at("rpe_rot_max_deg"), 0.5, 1e-9);
  EXPECT_NEAR(m.at("ate_max_m"), 0.0, 1e-12);
}

TEST(EvalTrajectory, NothingMatchedGivesNullStatistics) {
  ScratchDir dir;
  const auto m = run("{}", {}, {}, dir).values;
  EXPECT_DOUBLE_EQ(m.at("matched_count"), 0.0);
  for (const char* name : {"ate_rmse_m", "ate_mean_m", "ate_median_m", "ate_max_m", "rpe_trans_rmse_m",
                           "rpe_rot_rmse_deg", "alignment_scale"})
    EXPECT_TRUE(std::isnan(m.at(name))) << name;
}

TEST(EvalTrajectory, TooFewPosesForAnAlignmentAreRefused) {
  ScratchDir dir;
  const auto truth = helix();
  const std::vector<RigidTransform> two(truth.begin(), truth.begin() + 2);
  const std::string message = error_of([&] { run("{alignment: se3}", two, two, dir); });
  EXPECT_NE(message.find("needs at least 3 matched poses"), std::string::npos) << message;
  EXPECT_NE(message.find("close"), std::string::npos) << message;
  // None needs no fit.
  EXPECT_NEAR(run("{alignment: none}", two, two, dir).values.at("ate_max_m"), 0.0, 1e-15);
  // A sim3 fit on poses that never move has no scale.
  const std::vector<RigidTransform> still(5, truth[3]);
  const std::string scale_message = error_of([&] { run("{alignment: sim3}", still, truth, dir); });
  EXPECT_NE(scale_message.find("no scale"), std::string::npos) << scale_message;
}

TEST(EvalTrajectory, AlignmentFittedOnTheFirstPosesOnly) {
  ScratchDir dir;
  const auto truth = helix();
  std::vector<RigidTransform> estimate = truth;
  // From pose 20 on the estimate drifts off 1 m in z: fitted on the first 20, those stay exact.
  for (int i = 20; i < kPoses; ++i) estimate[i].translation[2] += 1.0;
  const auto m = run("{alignment: se3, align_frames: 20}", estimate, truth, dir).values;
  EXPECT_NEAR(m.at("ate_min_m"), 0.0, 1e-9);
  EXPECT_NEAR(m.at("ate_max_m"), 1.0, 1e-9);
  EXPECT_NEAR(m.at("ate_median_m"), 0.5, 1e-9);  // 20 zeros and 20 ones
}

TEST(EvalTrajectory, BadParameters) {
  ScratchDir dir;
  EXPECT_NE(error_of([&] { make_stage("stage: eval.trajectory\nparams: {alignment: affine}\n", dir.path()); })
                .find("alignment"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_stage("stage: eval.trajectory\nparams: {delta: 0}\n", dir.path()); }).find("delta"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_stage("stage: eval.trajectory\nparams: {align_frames: -1}\n", dir.path()); })
                .find("align_frames"),
            std::string::npos);
  auto h = make_stage("stage: eval.trajectory\nparams: {output_path: metrics.json}\n", dir.path());
  h.push("estimate", RigidTransform{});
  h.push("truth", RigidTransform{});
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("metrics.json"), std::string::npos) << message;
}

// Tilt sees roll and pitch, not yaw: a level, turning truth; the estimate 3 degrees off in yaw and
// rolled by 2 degrees about its own x axis (which is horizontal, so the tilt is exactly 2 degrees).
TEST(EvalTrajectory, TiltIsTheRollPitchErrorOnly) {
  ScratchDir dir;
  std::vector<RigidTransform> truth, estimate;
  for (int i = 0; i < 5; ++i) {
    truth.push_back(pose(visionpipe::detail::rotation_exp({0, 0, 0.3 * i}), {0.1 * i, 0, 0}));
    const double deg = M_PI / 180;
    estimate.push_back(pose(visionpipe::detail::rotation_exp({0, 0, 3 * deg}) * truth.back().rotation *
                                visionpipe::detail::rotation_exp({2 * deg, 0, 0}),
                            truth.back().translation));
  }
  const auto m = run("{alignment: none}", estimate, truth, dir).values;
  EXPECT_NEAR(m.at("tilt_rmse_deg"), 2.0, 1e-9);  // a turn about world z leaves the body's view of z alone
  EXPECT_NEAR(m.at("tilt_max_deg"), 2.0, 1e-9);
  EXPECT_GT(m.at("ate_rot_rmse_deg"), 3.0);
}
