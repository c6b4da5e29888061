// eval.angle on hand-made cases whose errors are worked out below.
#include <gtest/gtest.h>

#include <cmath>

#include "../../stage_test_support.hpp"
#include "angle.hpp"

using visionpipe::Metrics;
using visionpipe::RigidTransform;
using visionpipe::Scalar;
using vp_test::error_of;
using vp_test::make_stage;
using vp_test::ScratchDir;

namespace {

RigidTransform pose(double yaw_deg, double roll_deg = 0, std::string to = "body") {
  RigidTransform t;
  t.rotation = visionpipe::rotation_from_rpy(roll_deg * M_PI / 180, 0, yaw_deg * M_PI / 180);
  t.from_frame = "plate";
  t.to_frame = std::move(to);
  return t;
}

}  // namespace

// Mod 90: truth 12 deg; estimates 12.5 (+0.5), -77.0 (= 13 mod 90: +1), 101.0 (= 11: -1), none
// (missed). Errors 0.5, 1, -1: mean |e| 2.5/3, max 1, RMSE sqrt(2.25/3), bias 0.5/3.
TEST(EvalAngle, ErrorsModuloThePeriod) {
  ScratchDir dir;
  auto h = make_stage("stage: eval.angle\nparams: {period_deg: 90, frame: body}\n", dir.path());
  for (const double estimate : {12.5, -77.0, 101.0}) {
    h.push("estimate", Scalar{estimate, "deg"});
    h.push("truth", pose(12));
    h.run_frame();
  }
  h.push("truth", pose(12));
  h.run_frame();
  const auto per_frame = h.outputs_as<Metrics>("metrics");
  ASSERT_EQ(per_frame.size(), 4u);
  EXPECT_NEAR(per_frame[0]->values.at("error_deg"), 0.5, 1e-9);
  EXPECT_NEAR(per_frame[1]->values.at("error_deg"), 1.0, 1e-9);
  EXPECT_NEAR(per_frame[2]->values.at("error_deg"), -1.0, 1e-9);
  EXPECT_EQ(per_frame[3]->values.at("matched_count"), 0.0);
  EXPECT_EQ(per_frame[3]->values.count("error_deg"), 0u);
  h.close();
  const auto m = h.metrics().values;
  EXPECT_EQ(m.at("frames_count"), 4);
  EXPECT_EQ(m.at("matched_count"), 3);
  EXPECT_EQ(m.at("missed_count"), 1);
  EXPECT_NEAR(m.at("mean_error_deg"), 2.5 / 3, 1e-9);
  EXPECT_NEAR(m.at("max_error_deg"), 1.0, 1e-9);
  EXPECT_NEAR(m.at("rmse_deg"), std::sqrt(2.25 / 3), 1e-9);
  EXPECT_NEAR(m.at("mean_signed_error_deg"), 0.5 / 3, 1e-9);
}

// A heading (period 360): 101 against 12 is 89 off; truth_offset_deg scores another axis of the
// object (its y: 12 + 90 = 102, so 101 is -1).
TEST(EvalAngle, FullTurnAndTruthOffset) {
  ScratchDir dir;
  auto plain = make_stage("stage: eval.angle\n", dir.path());
  auto turned = make_stage("stage: eval.angle\nparams: {truth_offset_deg: 90}\n", dir.path());
  for (auto* h : {&plain, &turned}) {
    h->push("estimate", Scalar{101.0, "deg"});
    h->push("truth", pose(12));
    h->run_frame();
    h->close();
  }
  EXPECT_NEAR(plain.metrics().values.at("mean_signed_error_deg"), 89.0, 1e-9);
  EXPECT_NEAR(turned.metrics().values.at("mean_signed_error_deg"), -1.0, 1e-9);
  // -179 against 179 is 2 deg the short way round.
  EXPECT_NEAR(visionpipe::eval::AngleEval::wrapped_error_deg(-179, 179, 360), 2.0, 1e-9);
}

// Nothing scored: the error statistics have no value (NaN), never a zero error.
TEST(EvalAngle, NothingScoredIsNoValue) {
  ScratchDir dir;
  auto h = make_stage("stage: eval.angle\n", dir.path());
  h.push("truth", pose(3));
  h.run_frame();
  h.close();
  const auto m = h.metrics().values;
  EXPECT_EQ(m.at("missed_count"), 1);
  EXPECT_TRUE(std::isnan(m.at("mean_error_deg")));
  EXPECT_TRUE(std::isnan(m.at("max_error_deg")));
}

TEST(EvalAngle, BadParametersAndInputsAreRefused) {
  ScratchDir dir;
  EXPECT_NE(error_of([&] { make_stage("stage: eval.angle\nparams: {period_deg: 0}\n", dir.path()); }).find("period_deg"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_stage("stage: eval.angle\nparams: {max_tilt_deg: 95}\n", dir.path()); }).find("max_tilt_deg"),
            std::string::npos);
  auto framed = make_stage("stage: eval.angle\nparams: {frame: body}\n", dir.path());
  framed.push("truth", pose(0, 0, "world"));
  const std::string other = error_of([&] { framed.run_frame(); });
  EXPECT_NE(other.find("in frame 'world'"), std::string::npos) << other;
  auto tilted = make_stage("stage: eval.angle\n", dir.path());
  tilted.push("truth", pose(0, 60));
  const std::string lean = error_of([&] { tilted.run_frame(); });
  EXPECT_NE(lean.find("leans 60"), std::string::npos) << lean;
  auto radians = make_stage("stage: eval.angle\n", dir.path());
  radians.push("estimate", Scalar{0.2, "rad"});
  radians.push("truth", pose(0));
  const std::string unit = error_of([&] { radians.run_frame(); });
  EXPECT_NE(unit.find("'rad'"), std::string::npos) << unit;
}
