// geometry.goal_distance through the one-stage harness: the distance of the target with the given id
// to the goal (on the floor or in 3-D) as a scalar in metres, nothing when the target is absent,
// points in another frame refused, and its parameter mistakes.
#include <gtest/gtest.h>

#include <cmath>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Packet;
using visionpipe::Points3D;
using visionpipe::Scalar;

Points3D robots(std::initializer_list<std::pair<int, cv::Point3d>> list, const std::string& frame = "world") {
  Points3D p;
  p.frame = frame;
  for (const auto& [id, point] : list) {
    p.ids.push_back(id);
    p.points.push_back(point);
  }
  return p;
}

const std::string kStage = "frames:\n  - {child: world, parent: map}\nstage: geometry.goal_distance\nparams: ";

}  // namespace

TEST(GoalDistance, DistanceOfTheChosenTargetOnTheFloorAndIn3D) {
  ScratchDir dir;
  auto planar = make_stage(kStage + "{goal_m: [2, 2, 0], frame: world, id: 2}\n", dir.path());
  planar.push("points", Packet::make(robots({{1, {0, 0, 0}}, {2, {5, 6, 1.27}}})));
  planar.run_frame();
  planar.push("points", Packet::make(robots({{1, {0, 0, 0}}})));  // target 2 not localized: no reading
  planar.run_frame();
  const auto out = planar.outputs_as<Scalar>("distance");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(out[0]->value, 5.0);  // 3-4-5 on the floor; the mark's height does not count
  EXPECT_EQ(out[0]->unit, "m");
  planar.close();
  EXPECT_EQ(planar.metrics().values.at("measured_count"), 1);
  EXPECT_EQ(planar.metrics().values.at("calls_count"), 2);

  auto spatial = make_stage(kStage + "{goal_m: [2, 2, 0], frame: world, planar: false}\n", dir.path());
  spatial.push("points", Packet::make(robots({{7, {4, 3, 2}}})));  // id -1: the first point
  spatial.run_frame();
  ASSERT_EQ(spatial.outputs_as<Scalar>("distance").size(), 1u);
  EXPECT_DOUBLE_EQ(spatial.outputs_as<Scalar>("distance")[0]->value, 3.0);
  spatial.close();
  EXPECT_DOUBLE_EQ(spatial.metrics().values.at("min_distance_m"), 3.0);
}

TEST(GoalDistance, RefusesPointsInAnotherFrameAndBadParameters) {
  ScratchDir dir;
  auto h = make_stage(kStage + "{goal_m: [0, 0, 0], frame: world}\n", dir.path());
  h.push("points", Packet::make(robots({{0, {1, 0, 0}}}, "map")));
  const std::string other = error_of([&] { h.run_frame(); });
  EXPECT_NE(other.find("'map'"), std::string::npos) << other;
  EXPECT_NE(other.find("geometry.transform"), std::string::npos) << other;

  EXPECT_NE(error_of([&] { make_stage(kStage + "{goal_m: [0, 0], frame: world}\n", dir.path()); }).find("3 elements"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_stage(kStage + "{goal_m: [0, 0, 0]}\n", dir.path()); }).find("frame"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_stage(kStage + "{goal_m: [0, 0, 0], frame: world, id: -2}\n", dir.path()); })
                .find("id"),
            std::string::npos);
}
