// eval.position on hand-made cases whose errors are worked out below.
#include <gtest/gtest.h>

#include <cmath>

#include "../../stage_test_support.hpp"

using visionpipe::Metrics;
using visionpipe::Points3D;
using vp_test::error_of;
using vp_test::make_stage;
using vp_test::ScratchDir;

// Frame 0: truth (0, 0, 1) m, estimate 3 mm off in x and 4 mm in y -> 5 mm.
// Frame 1: truth (1, 1, 1) m, estimate 12 mm further in z            -> 12 mm.
// Frame 2: truth (0, 0, 2) m, estimate 3 mm short in x and 4 mm in z -> 5 mm.
// Euclidean errors 5, 12, 5: mean 22/3, RMSE sqrt((25 + 144 + 25) / 3), max 12, min 5,
// population std sqrt(mean of squares - mean²) = sqrt(194/3 - (22/3)²).
// Per axis (x: 3, 0, -3; y: 4, 0, 0; z: 0, 12, -4): mean x 0, |x| 2, max |x| 3, std x sqrt(6);
// mean z 8/3, |z| 16/3, std z sqrt(160/3 - 64/9), RMSE z sqrt(160/3).
TEST(EvalPosition, HandMadeErrors) {
  ScratchDir dir;
  auto h = make_stage("stage: eval.position\n", dir.path());
  const auto frame = [&](cv::Point3d estimate, cv::Point3d truth) {
    h.push("estimate", Points3D{{estimate}, {0}, "left"});
    h.push("truth", Points3D{{truth}, {0}, "left"});
    h.run_frame();
  };
  frame({0.003, 0.004, 1.0}, {0, 0, 1});
  frame({1, 1, 1.012}, {1, 1, 1});
  frame({-0.003, 0, 1.996}, {0, 0, 2});
  const auto per_frame = h.outputs_as<Metrics>("metrics");
  ASSERT_EQ(per_frame.size(), 3u);
  EXPECT_NEAR(per_frame[0]->values.at("error_mm"), 5.0, 1e-9);
  EXPECT_NEAR(per_frame[0]->values.at("error_x_mm"), 3.0, 1e-9);
  EXPECT_NEAR(per_frame[1]->values.at("error_z_mm"), 12.0, 1e-9);
  EXPECT_DOUBLE_EQ(per_frame[2]->values.at("matched_count"), 1.0);
  h.close();
  const auto m = h.metrics().values;
  const double tolerance = 1e-9;
  EXPECT_NEAR(m.at("mean_error_mm"), 22.0 / 3, tolerance);
  EXPECT_NEAR(m.at("rmse_mm"), std::sqrt(194.0 / 3), tolerance);
  EXPECT_NEAR(m.at("max_error_mm"), 12.0, tolerance);
  EXPECT_NEAR(m.at("min_error_mm"), 5.0, tolerance);
  EXPECT_NEAR(m.at("std_error_mm"), std::sqrt(194.0 / 3 - (22.0 / 3) * (22.0 / 3)), tolerance);
  EXPECT_NEAR(m.at("mean_error_x_mm"), 0.0, tolerance);
  EXPECT_NEAR(m.at("mean_abs_error_x_mm"), 2.0, tolerance);
  EXPECT_NEAR(m.at("max_abs_error_x_mm"), 3.0, tolerance);
  EXPECT_NEAR(m.at("std_error_x_mm"), std::sqrt(6.0), tolerance);
  EXPECT_NEAR(m.at("mean_error_y_mm"), 4.0 / 3, tolerance);
  EXPECT_NEAR(m.at("mean_error_z_mm"), 8.0 / 3, tolerance);
  EXPECT_NEAR(m.at("mean_abs_error_z_mm"), 16.0 / 3, tolerance);
  EXPECT_NEAR(m.at("std_error_z_mm"), std::sqrt(160.0 / 3 - 64.0 / 9), tolerance);
  EXPECT_NEAR(m.at("rmse_z_mm"), std::sqrt(160.0 / 3), tolerance);
  EXPECT_NEAR(m.at("frame0_error_mm"), 5.0, tolerance);
  EXPECT_NEAR(m.at("frame1_error_mm"), 12.0, tolerance);
  EXPECT_NEAR(m.at("frame2_error_mm"), 5.0, tolerance);
  EXPECT_DOUBLE_EQ(m.at("matched_count"), 3.0);
  EXPECT_DOUBLE_EQ(m.at("missed_count"), 0.0);
}

TEST(EvalPosition, MatchesByIdCountsMissedAndExtra) {
  ScratchDir dir;
  // Frames a and b differ: require_same_frame off compares them as they come.
  auto h = make_stage("stage: eval.position\nparams: {per_frame_limit: 1, require_same_frame: false}\n", dir.path());
  // Truth ids 0 and 1; the estimate has 1 (2 mm off) and 7 (no truth): one match, one miss, one extra.
  h.push("estimate", Points3D{{{0, 0, 3}, {5, 5, 5.002}}, {7, 1}, "a"});
  h.push("truth", Points3D{{{0, 0, 1}, {5, 5, 5}}, {0, 1}, "b"});
  h.run_frame();
  h.push("estimate", Points3D{{}, {}, "a"});  // nothing found this frame
  h.push("truth", Points3D{{{0, 0, 1}, {5, 5, 5}}, {0, 1}, "b"});
  h.run_frame();
  const auto per_frame = h.outputs_as<Metrics>("metrics");
  EXPECT_NEAR(per_frame[0]->values.at("error_mm"), 2.0, 1e-9);
  EXPECT_EQ(per_frame[1]->values.count("error_mm"), 0u);
  h.close();
  const auto m = h.metrics().values;
  EXPECT_DOUBLE_EQ(m.at("matched_count"), 1.0);
  EXPECT_DOUBLE_EQ(m.at("missed_count"), 3.0);
  EXPECT_DOUBLE_EQ(m.at("extra_count"), 1.0);
  EXPECT_NEAR(m.at("mean_error_mm"), 2.0, 1e-9);
  EXPECT_NEAR(m.at("frame0_error_mm"), 2.0, 1e-9);
}

TEST(EvalPosition, TruthIdsRestrictWhatIsEvaluated) {
  ScratchDir dir;
  auto h = make_stage("stage: eval.position\nparams: {truth_ids: [0]}\n", dir.path());
  // The scene's other target (id 1, e.g. clutter) is not what the pipeline localises.
  h.push("estimate", Points3D{{{0, 0, 1.001}}, {0}, "left"});
  h.push("truth", Points3D{{{0, 0, 1}, {1, 1, 1}}, {0, 1}, "left"});
  h.run_frame();
  h.close();
  EXPECT_DOUBLE_EQ(h.metrics().values.at("missed_count"), 0.0);
  EXPECT_NEAR(h.metrics().values.at("mean_error_mm"), 1.0, 1e-9);
}

TEST(EvalPosition, ByIndexAndSeveralTargetsPerFrame) {
  ScratchDir dir;
  auto h = make_stage("stage: eval.position\nparams: {match: index}\n", dir.path());
  h.push("estimate", Points3D{{{0, 0, 1.001}, {0, 0, 2.003}}, {}, "left"});
  h.push("truth", Points3D{{{0, 0, 1}, {0, 0, 2}}, {}, "left"});
  h.run_frame();
  h.close();
  const auto m = h.metrics().values;
  EXPECT_NEAR(m.at("frame0_id0_error_mm"), 1.0, 1e-9);
  EXPECT_NEAR(m.at("frame0_id1_error_mm"), 3.0, 1e-9);
  EXPECT_NEAR(m.at("mean_error_mm"), 2.0, 1e-9);
}

// Nothing matched: the counts, and error statistics without a value (NaN, null in metrics.json),
// never a zero error.
TEST(EvalPosition, NothingMatchedHasNoErrorValue) {
  ScratchDir dir;
  auto h = make_stage("stage: eval.position\n", dir.path());
  h.push("estimate", Points3D{{}, {}, "left"});
  h.push("truth", Points3D{{{0, 0, 1}}, {0}, "left"});
  h.run_frame();
  h.close();
  const auto m = h.metrics().values;
  EXPECT_DOUBLE_EQ(m.at("missed_count"), 1.0);
  for (const char* name : {"mean_error_mm", "rmse_mm", "max_error_mm", "min_error_mm", "std_error_mm",
                           "mean_error_x_mm", "rmse_z_mm"}) {
    ASSERT_EQ(m.count(name), 1u) << name;
    EXPECT_TRUE(std::isnan(m.at(name))) << name << " = " << m.at(name);
  }
}

// The errors 5, 12, 5 mm of HandMadeErrors against limits: 10 mm keeps 2 of 3 (no success), 12 mm
// (12.5: the 12 mm is 12 + rounding) all of them (success); the last frame's error is 5; a target missed is a failure whatever the
// errors; without success_limit_mm neither metric exists; a negative limit is refused.
// rmse_distance_m (the panoramic paper's Eq. 9): distances from the origin, not the 3-D error. A
// point 0.1 m off sideways at 1 m is 4.99 mm further (sqrt(1.01) - 1); one 20 mm short along its
// ray is 20 mm nearer.
TEST(EvalPosition, DistanceRmseIsTheRangeError) {
  ScratchDir dir;
  auto h = make_stage("stage: eval.position\n", dir.path());
  h.push("estimate", Points3D{{{1.0, 0.1, 0}}, {0}, "body"});
  h.push("truth", Points3D{{{1.0, 0, 0}}, {0}, "body"});
  h.run_frame();
  h.push("estimate", Points3D{{{0, 1.98, 0}}, {0}, "body"});
  h.push("truth", Points3D{{{0, 2.0, 0}}, {0}, "body"});
  h.run_frame();
  h.close();
  const auto m = h.metrics().values;
  const double sideways = (std::sqrt(1.01) - 1.0) * 1000.0, short_mm = -20.0;
  EXPECT_NEAR(m.at("mean_distance_error_mm"), (sideways + short_mm) / 2, 1e-9);
  EXPECT_NEAR(m.at("rmse_distance_m"), std::sqrt((sideways * sideways + short_mm * short_mm) / 2) / 1000.0, 1e-12);
  EXPECT_NEAR(m.at("mean_error_mm"), (100.0 + 20.0) / 2, 1e-9) << "the 3-D error is another figure";
}

// NEES e^T S^-1 e where the estimate carries a covariance: errors of 2 mm with sigma 1 mm (along
// x), 3 mm against a diagonal (1, 3, 3) mm sigma (along y: NEES 1), none without a covariance.
TEST(EvalPosition, NeesScoresTheEstimatesCovariance) {
  ScratchDir dir;
  auto h = make_stage("stage: eval.position\n", dir.path());
  const auto frame = [&](cv::Point3d error, std::vector<cv::Matx33d> covariance) {
    Points3D estimate{{cv::Point3d(1, 1, 1) + error}, {0}, "left"};
    estimate.covariance = std::move(covariance);
    h.push("estimate", estimate);
    h.push("truth", Points3D{{{1, 1, 1}}, {0}, "left"});
    h.run_frame();
  };
  frame({0.002, 0, 0}, {cv::Matx33d::eye() * 1e-6});                    // (2 / 1)^2 = 4
  frame({0, 0.003, 0}, {cv::Matx33d(1e-6, 0, 0, 0, 9e-6, 0, 0, 0, 9e-6)});  // (3 / 3)^2 = 1
  frame({0.010, 0, 0}, {});                                             // no covariance: not counted
  frame({0.004, 0, 0}, {cv::Matx33d::eye() * 1e-6});                    // 16: beyond the 95 % bound
  h.close();
  const auto m = h.metrics().values;
  EXPECT_EQ(m.at("nees_count"), 3);
  EXPECT_NEAR(m.at("mean_nees"), (4.0 + 1.0 + 16.0) / 3.0, 1e-9);
  EXPECT_NEAR(m.at("nees_within_95_pct"), 200.0 / 3.0, 1e-9);
  EXPECT_NEAR(m.at("mean_error_mm"), (2.0 + 3.0 + 10.0 + 4.0) / 4.0, 1e-9) << "every match scores its error";

  auto none = make_stage("stage: eval.position\n", dir.path());
  none.push("estimate", Points3D{{{1, 1, 1}}, {0}, "left"});
  none.push("truth", Points3D{{{1, 1, 1}}, {0}, "left"});
  none.run_frame();
  none.close();
  EXPECT_EQ(none.metrics().values.at("nees_count"), 0);
  EXPECT_TRUE(std::isnan(none.metrics().values.at("mean_nees"))) << "no covariance: no value, not 0";
}

TEST(EvalPosition, SuccessLimitAndLastError) {
  ScratchDir dir;
  const auto run = [&](const std::string& params, bool miss_one) {
    auto h = make_stage("stage: eval.position\nparams: " + params + "\n", dir.path());
    const auto frame = [&](cv::Point3d estimate, cv::Point3d truth) {
      h.push("estimate", Points3D{{estimate}, {0}, "left"});
      h.push("truth", Points3D{{truth}, {0}, "left"});
      h.run_frame();
    };
    frame({0.003, 0.004, 1.0}, {0, 0, 1});
    frame({1, 1, 1.012}, {1, 1, 1});
    frame({-0.003, 0, 1.996}, {0, 0, 2});
    if (miss_one) {
      h.push("estimate", Points3D{{}, {}, "left"});
      h.push("truth", Points3D{{{0, 0, 1}}, {0}, "left"});
      h.run_frame();
    }
    h.close();
    return h.metrics().values;
  };
  const auto strict = run("{success_limit_mm: 10}", false);
  EXPECT_NEAR(strict.at("within_limit_pct"), 200.0 / 3, 1e-9);
  EXPECT_EQ(strict.at("success"), 0);
  EXPECT_NEAR(strict.at("last_error_mm"), 5.0, 1e-9);
  const auto loose = run("{success_limit_mm: 12.5}", false);
  EXPECT_EQ(loose.at("within_limit_pct"), 100);
  EXPECT_EQ(loose.at("success"), 1);
  EXPECT_EQ(run("{success_limit_mm: 12.5}", true).at("success"), 0) << "a missed target is no success";
  const auto off = run("{}", false);
  EXPECT_EQ(off.count("success"), 0u);
  EXPECT_EQ(off.count("within_limit_pct"), 0u);
  EXPECT_NE(error_of([&] { make_stage("stage: eval.position\nparams: {success_limit_mm: -1}\n", dir.path()); })
                .find("success_limit_mm"),
            std::string::npos);
}

TEST(EvalPosition, BadInputsAreClearErrors) {
  ScratchDir dir;
  {
    auto h = make_stage("stage: eval.position\n", dir.path());
    h.push("estimate", Points3D{{{0, 0, 1}, {0, 0, 2}}, {0}, "left"});
    h.push("truth", Points3D{{{0, 0, 1}}, {0}, "left"});
    EXPECT_NE(error_of([&] { h.run_frame(); }).find("2 points but 1 ids"), std::string::npos);
  }
  {
    auto h = make_stage("stage: eval.position\n", dir.path());
    h.push("estimate", Points3D{{{0, 0, 1}}, {0}, "left"});
    h.push("truth", Points3D{{{0, 0, 1}, {0, 0, 2}}, {4, 4}, "left"});
    EXPECT_NE(error_of([&] { h.run_frame(); }).find("id 4 twice"), std::string::npos);
  }
  {
    // Like with like, by default: different frames are refused naming both.
    auto h = make_stage("stage: eval.position\n", dir.path());
    h.push("estimate", Points3D{{{0, 0, 1}}, {0}, "left_rectified"});
    h.push("truth", Points3D{{{0, 0, 1}}, {0}, "left"});
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find("the estimate is in frame 'left_rectified' but the truth in 'left': move one into the "
                           "other's frame with geometry.transform"),
              std::string::npos)
        << message;
  }
  {
    // A packet naming no frame cannot be checked: refused.
    auto h = make_stage("stage: eval.position\n", dir.path());
    h.push("estimate", Points3D{{{0, 0, 1}}, {0}, ""});
    h.push("truth", Points3D{{{0, 0, 1}}, {0}, "left"});
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find("the estimate names no coordinate frame (estimate '', truth 'left')"), std::string::npos)
        << message;
  }
  EXPECT_NE(error_of([&] { make_stage("stage: eval.position\nparams: {match: name}\n", dir.path()); }).find("match"),
            std::string::npos);
}
