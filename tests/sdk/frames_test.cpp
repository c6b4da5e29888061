// The frame tree (include/visionpipe/frames.hpp): lookups through the common ancestor on known
// geometry, dynamic samples at, around and away from the lookup time, and each refusal naming its
// frames (two parents, cycles, non-finite values, static and dynamic at once, no chain).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "visionpipe/frames.hpp"

namespace {

using ::testing::HasSubstr;
using visionpipe::FrameTree;
using visionpipe::RigidTransform;
using visionpipe::TransformDecl;

RigidTransform edge(const std::string& child, const std::string& parent, cv::Vec3d t, cv::Matx33d r = cv::Matx33d::eye()) {
  return {r, t, child, parent};
}

TransformDecl decl(const std::string& child, const std::string& parent, cv::Vec3d t, cv::Matx33d r = cv::Matx33d::eye(),
                   std::string origin = {}) {
  return {edge(child, parent, t, r), false, std::move(origin)};
}

void expect_point(const cv::Point3d& p, const cv::Point3d& expected) {
  EXPECT_NEAR(p.x, expected.x, 1e-12);
  EXPECT_NEAR(p.y, expected.y, 1e-12);
  EXPECT_NEAR(p.z, expected.z, 1e-12);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const visionpipe::Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RotationFromRpy, IsZYXAndTheQuaternionAgrees) {
  // yaw 90 deg turns x onto y; roll 90 deg turns y onto z.
  const cv::Matx33d yaw = visionpipe::rotation_from_rpy(0, 0, M_PI / 2);
  const cv::Vec3d x = yaw * cv::Vec3d(1, 0, 0);
  EXPECT_NEAR(x[1], 1, 1e-12);
  const cv::Matx33d roll = visionpipe::rotation_from_rpy(M_PI / 2, 0, 0);
  EXPECT_NEAR((roll * cv::Vec3d(0, 1, 0))[2], 1, 1e-12);
  // The optical frame of a camera looking along +x (x right, y down, z forward): rpy (-90, 0, -90) deg.
  const cv::Matx33d optical = visionpipe::rotation_from_rpy(-M_PI / 2, 0, -M_PI / 2);
  const cv::Vec3d forward = optical * cv::Vec3d(0, 0, 1), right = optical * cv::Vec3d(1, 0, 0);
  EXPECT_NEAR(forward[0], 1, 1e-12);
  EXPECT_NEAR(right[1], -1, 1e-12);
  const double s = std::sin(M_PI / 4), c = std::cos(M_PI / 4);
  const cv::Matx33d q = visionpipe::rotation_from_quaternion(0, 0, s, c);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(q.val[k], yaw.val[k], 1e-12);
}

// body at (1, 2, 0) in world, turned 90 deg; a camera 0.5 m ahead of the body; an arm 1 m to the
// left of the body, turned -90 deg. Chains up, down and across the tree.
TEST(FrameTree, LooksUpThroughTheCommonAncestor) {
  const FrameTree tree({decl("body", "world", {1, 2, 0}, visionpipe::rotation_from_rpy(0, 0, M_PI / 2)),
                        decl("camera", "body", {0.5, 0, 0}),
                        decl("arm", "body", {0, 1, 0}, visionpipe::rotation_from_rpy(0, 0, -M_PI / 2))});
  // camera -> world: the point 1 m ahead of the camera is 1.5 m ahead of the body, along world y.
  const RigidTransform camera_to_world = tree.lookup("world", "camera", 0);
  EXPECT_EQ(camera_to_world.from_frame, "camera");
  EXPECT_EQ(camera_to_world.to_frame, "world");
  expect_point(camera_to_world.apply({1, 0, 0}), {1, 3.5, 0});
  // world -> camera is its inverse.
  expect_point(tree.lookup("camera", "world", 0).apply({1, 3.5, 0}), {1, 0, 0});
  // camera -> arm, across: the camera's origin is 0.5 ahead, 1 right of the arm's origin in body
  // axes; in the arm's axes (turned -90 deg) that is x = 1, y = 0.5.
  expect_point(tree.lookup("arm", "camera", 0).apply({0, 0, 0}), {1, 0.5, 0});
  // A frame to itself is the identity, named.
  const RigidTransform same = tree.lookup("arm", "arm", 0);
  EXPECT_EQ(same.from_frame, "arm");
  expect_point(same.apply({1, 2, 3}), {1, 2, 3});
  EXPECT_TRUE(tree.has_frame("world"));
  EXPECT_EQ(tree.frame_names(), (std::vector<std::string>{"arm", "body", "camera", "world"}));
}

TEST(FrameTree, NoChainNamesBothFrames) {
  const FrameTree tree({decl("camera", "body", {0.5, 0, 0}), decl("marker", "room", {0, 0, 1})});
  EXPECT_THAT(error_of([&] { tree.lookup("room", "camera", 0); }),
              HasSubstr("no chain of transforms from frame 'camera' to frame 'room': 'camera' belongs to the tree of "
                        "'body', 'room' to the tree of 'room'"));
  EXPECT_THAT(error_of([&] { tree.lookup("world", "camera", 0); }),
              HasSubstr("from frame 'camera' to frame 'world': 'world' is not in the frame tree (frames: body, camera, marker, room)"));
  EXPECT_THAT(error_of([&] { tree.lookup("body", "", 0); }), HasSubstr("a frame name is empty"));
}

TEST(FrameTree, RefusesTwoParentsCyclesAndBadValuesNamingTheFrames) {
  const auto problems = visionpipe::check_transforms(
      {decl("camera", "body", {0, 0, 0}, cv::Matx33d::eye(), "a.yaml:3:5"), decl("camera", "mast", {0, 0, 0}),
       decl("a", "b", {0, 0, 0}), decl("b", "c", {0, 0, 0}), decl("c", "a", {0, 0, 0}),
       decl("imu", "body", {std::numeric_limits<double>::quiet_NaN(), 0, 0}),
       decl("lidar", "body", {0, 0, 0}, cv::Matx33d(1, 0, 0, 0, 1, 0, 0, 0, -1)), decl("self", "self", {0, 0, 0})});
  ASSERT_EQ(problems.size(), 5u);
  EXPECT_EQ(problems[0].index, 1u);
  EXPECT_EQ(problems[0].message, "frame 'camera' has two parents: 'body' (a.yaml:3:5) and 'mast' here; a frame has one parent");
  EXPECT_EQ(problems[1].index, 4u);  // the declaration that closes the cycle
  EXPECT_EQ(problems[1].message, "the transforms form a cycle: 'a' -> 'b' -> 'c' -> 'a'; frames form a tree");
  EXPECT_EQ(problems[2].index, 5u);
  EXPECT_THAT(problems[2].message, HasSubstr("'imu' -> 'body' has a non-finite value"));
  EXPECT_THAT(problems[3].message, HasSubstr("'lidar' -> 'body' has a rotation that is not one"));
  EXPECT_THAT(problems[4].message, HasSubstr("frame 'self' cannot be its own parent"));
  // The constructor throws the first, with its origin; add() checks against what the tree holds.
  FrameTree tree({decl("camera", "body", {0, 0, 0}, cv::Matx33d::eye(), "a.yaml:3:5")});
  EXPECT_THAT(error_of([&] { tree.add(decl("body", "camera", {0, 0, 0}, cv::Matx33d::eye(), "rig.yaml:7:3")); }),
              HasSubstr("cycle: 'body' -> 'camera' -> 'body'; frames form a tree (rig.yaml:7:3)"));
  tree.add(decl("body", "world", {0, 0, 1}));
  expect_point(tree.lookup("world", "camera", 0).apply({0, 0, 0}), {0, 0, 1});
}

// body -> world moves at 1 m/s along x and turns at 90 deg/s; samples at 0 and 1 s.
TEST(FrameTree, DynamicEdgesAreTakenAtTheLookupTime) {
  FrameTree tree({decl("camera", "body", {0, 0.5, 0}), {edge("body", "world", {0, 0, 0}), true, "p.yaml:4:5"}});
  EXPECT_THAT(error_of([&] { tree.lookup("world", "camera", 0); }),
              HasSubstr("the dynamic transform 'body' -> 'world' (p.yaml:4:5) has no sample for this call"));
  // Below the dynamic edge nothing needs it.
  expect_point(tree.lookup("body", "camera", 0).apply({0, 0, 0}), {0, 0.5, 0});
  tree.set_dynamic(edge("body", "world", {0, 0, 0}), 0);
  tree.set_dynamic(edge("body", "world", {1, 0, 0}, visionpipe::rotation_from_rpy(0, 0, M_PI / 2)), 1'000'000'000);
  std::int64_t age = -1;
  // Halfway: 0.5 m along x, turned 45 deg: the camera's origin (0.5 m left of the body) is at
  // (0.5 - 0.5 sin 45, 0.5 cos 45).
  expect_point(tree.lookup("world", "camera", 500'000'000, &age).apply({0, 0, 0}),
               {0.5 - 0.5 * std::sin(M_PI / 4), 0.5 * std::cos(M_PI / 4), 0});
  EXPECT_EQ(age, 0);
  // After the last sample it is held, and the lookup says for how long.
  expect_point(tree.lookup("world", "camera", 1'250'000'000, &age).apply({0, 0, 0}), {0.5, 0, 0});
  EXPECT_EQ(age, 250'000'000);
  // A sample given the other way round (world -> body) feeds the same edge.
  tree.clear_dynamic();
  tree.set_dynamic(edge("body", "world", {2, 0, 0}).inverse(), 0);
  expect_point(tree.lookup("world", "camera", 0).apply({0, 0, 0}), {2, 0.5, 0});
  // Undeclared dynamic edges join the tree for the call and leave with clear_dynamic().
  tree.set_dynamic(edge("target", "world", {5, 0, 0}), 0);
  expect_point(tree.lookup("camera", "target", 0).apply({0, 0, 0}), {3, -0.5, 0});
  tree.clear_dynamic();
  EXPECT_FALSE(tree.has_frame("target"));
}

TEST(FrameTree, ADynamicEdgeMustNotAlsoBeStaticNorBreakTheTree) {
  FrameTree tree({decl("camera", "body", {0, 0, 0}, cv::Matx33d::eye(), "pairs.yaml:9:5")});
  EXPECT_THAT(error_of([&] { tree.set_dynamic(edge("camera", "body", {1, 0, 0}), 0, "input 'transforms'"); }),
              HasSubstr("the transform between frames 'camera' and 'body' arrives as a dynamic transform from input "
                        "'transforms' but is also declared static (pairs.yaml:9:5): ambiguous"));
  EXPECT_THAT(error_of([&] { tree.set_dynamic(edge("body", "camera", {1, 0, 0}), 0); }), HasSubstr("ambiguous"));
  EXPECT_THAT(error_of([&] { tree.set_dynamic(edge("camera", "mast", {1, 0, 0}), 0); }),
              HasSubstr("gives frame 'camera' a second parent: it has 'body' (pairs.yaml:9:5)"));
  tree.set_dynamic(edge("body", "world", {0, 0, 0}), 0);
  EXPECT_THAT(error_of([&] { tree.set_dynamic(edge("world", "camera", {0, 0, 0}), 0); }),
              HasSubstr("would close a cycle: 'camera' already reaches 'world' through its parents"));
  EXPECT_THAT(error_of([&] { tree.set_dynamic(edge("", "world", {0, 0, 0}), 0); }), HasSubstr("names no frame"));
  EXPECT_THAT(error_of([&] {
                tree.set_dynamic(edge("mast", "world", {std::numeric_limits<double>::infinity(), 0, 0}), 0);
              }),
              HasSubstr("'mast' -> 'world' is not finite"));
}

}  // namespace
