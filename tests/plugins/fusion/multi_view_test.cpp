// fusion.multi_view through the one-stage harness: two views' measurements of one target fused by
// covariance (the information-weighted mean), two targets kept apart by the gate, a track that
// follows a target at constant velocity and coasts through frames without measurements, is
// dropped after max_coast_s, and its mistakes.
#include <gtest/gtest.h>

#include <cmath>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Packet;
using visionpipe::Points3D;

Points3D view(std::vector<cv::Point3d> points, double sigma, const std::string& frame = "body") {
  Points3D p;
  p.frame = frame;
  p.points = std::move(points);
  for (size_t k = 0; k < p.points.size(); ++k) {
    p.ids.push_back(static_cast<int>(k));
    p.covariance.push_back(cv::Matx33d::eye() * (sigma * sigma));
  }
  return p;
}

const std::string kStage = "frames:\n  - {child: body, parent: world}\nstage: fusion.multi_view\nparams: ";
constexpr std::int64_t kStep = 100'000'000;  // 10 Hz

}  // namespace

TEST(FusionMultiView, FusesOneTargetSeenTwiceAndKeepsTwoTargetsApart) {
  ScratchDir dir;
  auto h = make_stage(kStage + "{confirm_hits: 1}\n", dir.path());
  // View 0: the target at x = 1.00 (sigma 1 cm) and another target 1 m away; view 1: the first at
  // x = 1.03 (sigma 2 cm). Fused: (1.00 / 1 + 1.03 / 4) / (1 + 1 / 4) = 1.006, sigma^2 = 0.8 cm^2.
  h.push("measurements", Packet::make(view({{1.00, 0, 0}, {1.0, 1.0, 0}}, 0.01), 0, 0));
  h.push("measurements", Packet::make(view({{1.03, 0, 0}}, 0.02), 0, 0));
  h.run_frame();
  const auto fused = h.outputs_as<Points3D>("fused");
  ASSERT_EQ(fused.size(), 1u);
  ASSERT_EQ(fused[0]->points.size(), 2u) << "one fused target and the other one";
  EXPECT_NEAR(fused[0]->points[0].x, 1.006, 1e-9);
  EXPECT_NEAR(fused[0]->covariance[0](0, 0), 0.8e-4, 1e-12);
  EXPECT_NE(fused[0]->ids[0], fused[0]->ids[1]) << "two tracks";
  h.close();
  EXPECT_EQ(h.metrics().values.at("merged_count"), 1);
  EXPECT_EQ(h.metrics().values.at("tracks_started_count"), 2);
}

TEST(FusionMultiView, TracksAtConstantVelocityAndCoastsThroughGaps) {
  ScratchDir dir;
  auto h = make_stage(kStage + "{accel_sigma_mps2: 0.1, max_coast_s: 0.35}\n", dir.path());
  // The target moves at 1 m/s along y; measured (exactly, sigma 1 mm) in frames 0-9, then nothing.
  for (int k = 0; k < 14; ++k) {
    const double y = 0.1 * k;
    h.push("measurements", Packet::make(k < 10 ? view({{2.0, y, 0}}, 0.001) : view({}, 0.001), k, k * kStep));
    h.run_frame();
  }
  const auto tracks = h.outputs_as<Points3D>("tracks");
  ASSERT_EQ(tracks.size(), 14u);
  EXPECT_TRUE(tracks[0]->points.empty()) << "confirmed after its second update";
  ASSERT_EQ(tracks[9]->points.size(), 1u);
  EXPECT_NEAR(tracks[9]->points[0].y, 0.9, 0.002);
  // Coasting: frames 10-12 predicted at 1 m/s (within 0.35 s of the last update), then dropped.
  for (int k = 10; k <= 12; ++k) {
    ASSERT_EQ(tracks[k]->points.size(), 1u) << k;
    EXPECT_NEAR(tracks[k]->points[0].y, 0.1 * k, 0.01) << k;
    EXPECT_GT(tracks[k]->covariance[0](1, 1), tracks[9]->covariance[0](1, 1)) << "growing while it coasts";
  }
  EXPECT_TRUE(tracks[13]->points.empty()) << "0.4 s without a measurement: dropped";
  h.close();
  EXPECT_EQ(h.metrics().values.at("tracks_started_count"), 1);
  EXPECT_NEAR(h.metrics().values.at("longest_coast_s"), 0.3, 1e-9);
}

TEST(FusionMultiView, RefusesAnotherFrameAndBadParameters) {
  ScratchDir dir;
  auto h = make_stage(kStage + "{}\n", dir.path());
  h.push("measurements", Packet::make(view({{1, 0, 0}}, 0.01, "pair0_left"), 0, 0));
  const std::string frame = error_of([&] { h.run_frame(); });
  EXPECT_NE(frame.find("'pair0_left'"), std::string::npos) << frame;
  EXPECT_NE(frame.find("connection 0"), std::string::npos) << frame;
  EXPECT_NE(error_of([&] { make_stage(kStage + "{gate_chi2: 0}\n", dir.path()); }).find("gate_chi2"), std::string::npos);
  EXPECT_NE(error_of([&] { make_stage(kStage + "{confirm_hits: 0}\n", dir.path()); }).find("confirm_hits"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_stage(kStage + "{frame: nowhere}\n", dir.path()); }).find("nowhere"), std::string::npos);
}
