// geometry.relative_position through the one-stage harness: the displacement from one target to
// another (chosen by id on each input) with the sum of their covariances, its length, nothing when
// either target is absent, packets in two frames refused, and its parameter mistakes.
#include <gtest/gtest.h>

#include <cmath>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Packet;
using visionpipe::Points3D;
using visionpipe::Scalar;

Points3D targets(std::initializer_list<std::pair<int, cv::Point3d>> list, const std::string& frame = "body",
                 double sigma_m = 0.0) {
  Points3D p;
  p.frame = frame;
  for (const auto& [id, point] : list) {
    p.ids.push_back(id);
    p.points.push_back(point);
    if (sigma_m > 0) p.covariance.push_back(cv::Matx33d::eye() * (sigma_m * sigma_m));
  }
  return p;
}

const std::string kStage = "frames:\n  - {child: body, parent: world}\nstage: geometry.relative_position\nparams: ";

}  // namespace

TEST(RelativePosition, DisplacementBetweenTwoPairsTargetsWithSummedCovariance) {
  ScratchDir dir;
  auto h = make_stage(kStage + "{from_id: 0, to_id: 1, output_id: 5}\n", dir.path());
  // Pair I sees target 0 in front (+x), pair II target 1 to the left (+y).
  h.push("from", Packet::make(targets({{0, {1.5, 0.1, 0.15}}}, "body", 0.01)));
  h.push("to", Packet::make(targets({{1, {-0.1, 1.6, 0.15}}}, "body", 0.02)));
  h.run_frame();
  const auto relative = h.outputs_as<Points3D>("relative");
  ASSERT_EQ(relative.size(), 1u);
  ASSERT_EQ(relative[0]->points.size(), 1u);
  EXPECT_NEAR(relative[0]->points[0].x, -1.6, 1e-12);
  EXPECT_NEAR(relative[0]->points[0].y, 1.5, 1e-12);
  EXPECT_NEAR(relative[0]->points[0].z, 0.0, 1e-12);
  EXPECT_EQ(relative[0]->ids, std::vector<int>{5});
  EXPECT_EQ(relative[0]->frame, "body");
  ASSERT_EQ(relative[0]->covariance.size(), 1u);
  EXPECT_NEAR(relative[0]->covariance[0](0, 0), 0.01 * 0.01 + 0.02 * 0.02, 1e-15);
  EXPECT_NEAR(relative[0]->covariance[0](0, 1), 0.0, 1e-15);
  const auto distance = h.outputs_as<Scalar>("distance");
  ASSERT_EQ(distance.size(), 1u);
  EXPECT_NEAR(distance[0]->value, std::sqrt(1.6 * 1.6 + 1.5 * 1.5), 1e-12);
  EXPECT_EQ(distance[0]->unit, "m");
}

TEST(RelativePosition, OnePacketOnBothInputsAndMissingTargets) {
  ScratchDir dir;
  auto h = make_stage(kStage + "{from_id: 3, to_id: 7}\n", dir.path());
  const Points3D tracks = targets({{7, {2, 2, 0}}, {3, {1, 0, 0}}});  // no covariance: none out
  h.push("from", Packet::make(tracks));
  h.push("to", Packet::make(tracks));
  h.run_frame();
  h.push("from", Packet::make(targets({{3, {1, 0, 0}}})));  // target 7 not seen this frame
  h.push("to", Packet::make(targets({{4, {0, 0, 0}}})));
  h.run_frame();
  const auto relative = h.outputs_as<Points3D>("relative");
  ASSERT_EQ(relative.size(), 1u);
  EXPECT_EQ(relative[0]->points[0], cv::Point3d(1, 2, 0));
  EXPECT_TRUE(relative[0]->covariance.empty());
  EXPECT_EQ(relative[0]->ids, std::vector<int>{0});
  h.close();
  const auto m = h.metrics().values;
  EXPECT_EQ(m.at("calls_count"), 2);
  EXPECT_EQ(m.at("measured_count"), 1);
  EXPECT_EQ(m.at("missing_count"), 1);
  EXPECT_NEAR(m.at("mean_distance_m"), std::sqrt(5.0), 1e-12);
}

TEST(RelativePosition, NoMeasurementGivesNoMeanDistance) {
  ScratchDir dir;
  auto h = make_stage(kStage + "{}\n", dir.path());
  h.push("from", Packet::make(targets({{0, {1, 0, 0}}})));
  h.push("to", Packet::make(targets({{0, {1, 0, 0}}})));  // target 1 never seen
  h.run_frame();
  EXPECT_TRUE(h.outputs_as<Points3D>("relative").empty());
  h.close();
  EXPECT_TRUE(std::isnan(h.metrics().values.at("mean_distance_m")));
}

TEST(RelativePosition, RefusesTwoFramesAndBadParameters) {
  ScratchDir dir;
  auto h = make_stage(kStage + "{}\n", dir.path());
  h.push("from", Packet::make(targets({{0, {1, 0, 0}}}, "body")));
  h.push("to", Packet::make(targets({{1, {0, 1, 0}}}, "world")));
  const std::string frames = error_of([&] { h.run_frame(); });
  EXPECT_NE(frames.find("'body'"), std::string::npos) << frames;
  EXPECT_NE(frames.find("'world'"), std::string::npos) << frames;

  const std::string same = error_of([&] { make_stage(kStage + "{from_id: 2, to_id: 2}\n", dir.path()); });
  EXPECT_NE(same.find("to_id"), std::string::npos) << same;
  EXPECT_NE(same.find("itself"), std::string::npos) << same;
  EXPECT_NE(error_of([&] { make_stage(kStage + "{output_id: -1}\n", dir.path()); }).find("output_id"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_stage(kStage + "{from_id: x}\n", dir.path()); }).find("from_id"),
            std::string::npos);
}
