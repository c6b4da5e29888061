// geometry.transform through the one-stage harness: points and a pose moved along static and
// dynamic chains of known geometry, and each refusal (a bad parameter, an unknown target frame, a
// packet naming no frame, a missing chain, a dynamic edge that is also static).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include <visionpipe/frames.hpp>

#include "../stage_test_support.hpp"

using ::testing::HasSubstr;
using visionpipe::Packet;
using visionpipe::Points3D;
using visionpipe::RigidTransform;
using vp_test::error_of;
using vp_test::make_stage;
using vp_test::ScratchDir;

namespace {

// A camera 0.5 m ahead of the body, looking forward (optical z = body x, optical x = body -y).
constexpr const char* kFrames = R"(
frames:
  - {child: camera, parent: body, translation: [0.5, 0, 0], rpy_deg: [-90, 0, -90]}
  - {child: body, parent: world, dynamic: true}
)";

Points3D points_in(const std::string& frame, std::vector<cv::Point3d> points) {
  Points3D p;
  p.points = std::move(points);
  for (size_t i = 0; i < p.points.size(); ++i) p.ids.push_back(static_cast<int>(10 + i));
  p.frame = frame;
  return p;
}

void expect_point(const cv::Point3d& p, const cv::Point3d& expected) {
  EXPECT_NEAR(p.x, expected.x, 1e-12);
  EXPECT_NEAR(p.y, expected.y, 1e-12);
  EXPECT_NEAR(p.z, expected.z, 1e-12);
}

TEST(GeometryTransform, MovesPointsAlongAStaticChain) {
  ScratchDir dir;
  auto h = make_stage(std::string("stage: geometry.transform\nparams: {target_frame: body}\n") + kFrames, dir.path());
  // 2 m ahead of the camera, 0.1 m to its right, 0.2 m below: 2.5 m ahead of the body, 0.1 m to its
  // right (y = -0.1), 0.2 m down.
  h.push("points", points_in("camera", {{0.1, 0.2, 2.0}, {0, 0, 0}}));
  ASSERT_TRUE(h.run_frame());
  const auto out = h.outputs_as<Points3D>("points");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0]->frame, "body");
  EXPECT_EQ(out[0]->ids, (std::vector<int>{10, 11}));
  expect_point(out[0]->points[0], {2.5, -0.1, -0.2});
  expect_point(out[0]->points[1], {0.5, 0, 0});
  h.close();
  const auto m = h.metrics();
  EXPECT_EQ(m.values.at("points_count"), 2);
  EXPECT_EQ(m.values.at("calls_count"), 1);
  EXPECT_EQ(m.values.at("max_transform_age_ms"), 0);
}

// A covariance turns with the points: the camera's depth variance (along optical z) becomes the
// body's variance along x; its x variance the body's y variance.
TEST(GeometryTransform, TurnsEachPointsCovariance) {
  ScratchDir dir;
  auto h = make_stage(std::string("stage: geometry.transform\nparams: {target_frame: body}\n") + kFrames, dir.path());
  Points3D p = points_in("camera", {{0, 0, 2.0}});
  p.covariance = {cv::Matx33d::diag({1e-4, 4e-4, 9e-4})};
  h.push("points", p);
  ASSERT_TRUE(h.run_frame());
  const auto out = h.outputs_as<Points3D>("points");
  ASSERT_EQ(out[0]->covariance.size(), 1u);
  const cv::Matx33d& c = out[0]->covariance[0];
  EXPECT_NEAR(c(0, 0), 9e-4, 1e-15);  // body x = optical z
  EXPECT_NEAR(c(1, 1), 1e-4, 1e-15);  // body y = -optical x
  EXPECT_NEAR(c(2, 2), 4e-4, 1e-15);  // body z = -optical y
  EXPECT_NEAR(c(0, 1), 0, 1e-15);
}

// body -> world from the transforms input: the body 1 m along world y, turned 90 deg.
TEST(GeometryTransform, ChainsADynamicEdgeAndAPose) {
  ScratchDir dir;
  auto h = make_stage(std::string("stage: geometry.transform\nparams: {target_frame: world}\n") + kFrames, dir.path());
  RigidTransform body_to_world{visionpipe::rotation_from_rpy(0, 0, M_PI / 2), {0, 1, 0}, "body", "world"};
  h.push("transforms", Packet::make(body_to_world, 0, 1'000'000));
  h.push("points", Packet::make(points_in("camera", {{0, 0, 2.0}}), 0, 1'000'000));
  // A pose of a marker 1 m ahead of the body, in the body frame.
  h.push("pose", Packet::make(RigidTransform{cv::Matx33d::eye(), {1, 0, 0}, "marker", "body"}, 0, 1'000'000));
  ASSERT_TRUE(h.run_frame());
  // 2.5 m ahead of the body = 2.5 m along world y from (0, 1, 0).
  expect_point(h.outputs_as<Points3D>("points")[0]->points[0], {0, 3.5, 0});
  const auto pose = h.outputs_as<RigidTransform>("pose");
  ASSERT_EQ(pose.size(), 1u);
  EXPECT_EQ(pose[0]->from_frame, "marker");
  EXPECT_EQ(pose[0]->to_frame, "world");
  expect_point(pose[0]->apply({0, 0, 0}), {0, 2, 0});
  // Without the dynamic sample the chain is incomplete: an error naming the edge.
  h.push("points", Packet::make(points_in("camera", {{0, 0, 1}}), 0, 2'000'000));
  EXPECT_THAT(error_of([&] { h.run_frame(); }),
              HasSubstr("failed in process at frame 1: the dynamic transform 'body' -> 'world' (harness YAML:6:5) has "
                        "no sample for this call"));
}

// A sample away from the call's timestamp is held, and the metric says by how much.
TEST(GeometryTransform, ReportsHowLongADynamicSampleWasHeld) {
  ScratchDir dir;
  auto h = make_stage(std::string("stage: geometry.transform\nparams: {target_frame: world}\n") + kFrames, dir.path());
  h.push("transforms", Packet::make(RigidTransform{cv::Matx33d::eye(), {1, 0, 0}, "body", "world"}, 0, 40'000'000));
  h.push("points", Packet::make(points_in("camera", {{0, 0, 0}}), 0, 65'000'000));
  ASSERT_TRUE(h.run_frame());
  expect_point(h.outputs_as<Points3D>("points")[0]->points[0], {1.5, 0, 0});
  h.close();
  EXPECT_DOUBLE_EQ(h.metrics().values.at("max_transform_age_ms"), 25.0);
}

TEST(GeometryTransform, RefusesBadParametersAtValidateTime) {
  ScratchDir dir;
  EXPECT_THAT(error_of([&] { make_stage(std::string("stage: geometry.transform\nparams: {}\n") + kFrames, dir.path()); }),
              HasSubstr("required parameter 'target_frame' (string) is not set"));
  EXPECT_THAT(error_of([&] { make_stage(std::string("stage: geometry.transform\nparams: {target_frame: ''}\n") + kFrames, dir.path()); }),
              HasSubstr("must not be empty"));
  // source_frame: declared, and joined to target_frame by the tree; a gap is named at its line.
  EXPECT_THAT(error_of([&] {
                make_stage(std::string("stage: geometry.transform\nparams: {target_frame: body, source_frame: marker}\n") +
                               kFrames + "  - {child: marker, parent: room}\n",
                           dir.path());
              }),
              HasSubstr("harness YAML:2:44: error: node 'geometry.transform', key 'source_frame': no chain of transforms "
                        "joins frame 'marker' (parameter 'source_frame', in the tree of 'room') and frame 'body' "
                        "(parameter 'target_frame', in the tree of 'world'): a gap in the frame tree"));
  EXPECT_THAT(error_of([&] { make_stage(std::string("stage: geometry.transform\nparams: {target_frame: wrld}\n") + kFrames, dir.path()); }),
              HasSubstr("harness YAML:2:24: error: node 'geometry.transform', key 'target_frame': parameter 'target_frame' "
                        "names frame 'wrld', which the pipeline's frame tree does not have (frames: body, camera, world)"));
  EXPECT_THAT(error_of([&] { make_stage(std::string("stage: geometry.transform\nparams: {target_frame: wrld}\n") + kFrames, dir.path()); }),
              HasSubstr("did you mean world?"));
  EXPECT_THAT(error_of([&] { make_stage("stage: geometry.transform\nparams: {target_frame: x, extra: 1}\n", dir.path()); }),
              HasSubstr("has no parameter 'extra'"));
  // A cycle in the snippet's frames block, at its line.
  EXPECT_THAT(error_of([&] {
                make_stage("stage: geometry.transform\nparams: {target_frame: a}\nframes:\n  - {child: a, parent: b}\n"
                           "  - {child: b, parent: a}\n",
                           dir.path());
              }),
              HasSubstr("harness YAML:5:5: error: key 'frames': the transforms form a cycle: 'a' -> 'b' -> 'a'"));
}

TEST(GeometryTransform, RefusesPointsInAnotherFrameThanSourceFrame) {
  ScratchDir dir;
  auto h = make_stage(std::string("stage: geometry.transform\nparams: {target_frame: body, source_frame: camera}\n") +
                          kFrames,
                      dir.path());
  h.push("points", points_in("body", {{0, 0, 1}}));
  EXPECT_THAT(error_of([&] { h.run_frame(); }),
              HasSubstr("the points are in frame 'body', but source_frame says they arrive in 'camera'"));
}

TEST(GeometryTransform, RefusesPacketsWithoutAFrameAndMissingChains) {
  ScratchDir dir;
  auto h = make_stage(std::string("stage: geometry.transform\nid: to_body\nparams: {target_frame: body}\n") + kFrames +
                          "  - {child: marker, parent: room}\n",
                      dir.path());
  h.push("points", points_in("", {{0, 0, 1}}));
  EXPECT_THAT(error_of([&] { h.run_frame(); }),
              HasSubstr("node 'to_body' (stage geometry.transform, plugin geometry) failed in process at frame 0: the "
                        "points name no frame (the stage that made them must set it), so they cannot be moved to frame 'body'"));
  h.push("points", points_in("marker", {{0, 0, 1}}));
  EXPECT_THAT(error_of([&] { h.run_frame(); }),
              HasSubstr("no chain of transforms from frame 'marker' to frame 'body': 'marker' belongs to the tree of "
                        "'room', 'body' to the tree of"));
  h.push("points", points_in("lidar", {{0, 0, 1}}));
  EXPECT_THAT(error_of([&] { h.run_frame(); }),
              HasSubstr("from frame 'lidar' to frame 'body': 'lidar' is not in the frame tree"));
  // A dynamic transform for an edge the pipeline declares static is ambiguous.
  h.push("transforms", RigidTransform{cv::Matx33d::eye(), {0, 0, 0}, "camera", "body"});
  h.push("points", points_in("camera", {{0, 0, 1}}));
  EXPECT_THAT(error_of([&] { h.run_frame(); }),
              HasSubstr("the transform between frames 'camera' and 'body' arrives as a dynamic transform from input "
                        "'transforms' connection 0 but is also declared static (harness YAML:6:5): ambiguous"));
}

}  // namespace
