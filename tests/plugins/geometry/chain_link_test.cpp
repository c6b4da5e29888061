// geometry.chain_link through the one-stage harness: robot 2, placed at the position robot 1
// measured and turned by its IMU, moves what its camera measured into the world through the frame
// tree (camera -> body static, body -> world the pose it builds); the covariance composed from the
// measurement's, the observer position's and the attitude's; nothing emitted without the observer;
// the IMU on its own static edge; its mistakes named.
#include <gtest/gtest.h>

#include <cmath>

#include <visionpipe/frames.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Packet;
using visionpipe::Points3D;
using visionpipe::RigidTransform;

constexpr double kPi = 3.14159265358979323846;

Points3D points_in(const std::string& frame, std::vector<cv::Point3d> pts, std::vector<int> ids,
                   std::vector<cv::Matx33d> covariance = {}) {
  Points3D p;
  p.frame = frame;
  p.points = std::move(pts);
  p.ids = std::move(ids);
  p.covariance = std::move(covariance);
  return p;
}

RigidTransform yaw_of(const std::string& from, double yaw) {
  return {visionpipe::rotation_from_rpy(0, 0, yaw), {0, 0, 0}, from, "world"};
}

// r2/cam: 0.2 m ahead of r2/body, looking along the body's x (a plain translation keeps the sums
// readable); r2/imu turned by 90 deg about z on the body.
const std::string kStage =
    "frames:\n"
    "  - {child: r2/cam, parent: r2/body, translation: [0.2, 0, 0]}\n"
    "  - {child: r2/imu, parent: r2/body, rpy_deg: [0, 0, 90]}\n"
    "  - {child: r2/body, parent: world, dynamic: true}\n"
    "stage: geometry.chain_link\nparams: ";

}  // namespace

TEST(ChainLink, PlacesTheRobotByTheObserverAndTurnsItByItsImu) {
  ScratchDir dir;
  auto h = make_stage(kStage + "{body_frame: r2/body, observer_id: 1}\n", dir.path());
  // Robot 1 measured robot 2 (id 1) at (2, 1, 0); robot 2's IMU says yaw 90 deg; robot 2's camera
  // sees robot 3 (id 2) 1 m ahead of the camera: 1.2 m ahead of robot 2's centre, i.e. along +y.
  h.push("observer", Packet::make(points_in("world", {{5, 5, 5}, {2, 1, 0}}, {0, 1})));
  h.push("orientation", Packet::make(yaw_of("r2/body", kPi / 2)));
  h.push("points", Packet::make(points_in("r2/cam", {{1, 0, 0}}, {2})));
  h.run_frame();
  const auto out = h.outputs_as<Points3D>("points");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0]->frame, "world");
  ASSERT_EQ(out[0]->points.size(), 1u);
  EXPECT_NEAR(out[0]->points[0].x, 2.0, 1e-12);
  EXPECT_NEAR(out[0]->points[0].y, 2.2, 1e-12);
  EXPECT_NEAR(out[0]->points[0].z, 0.0, 1e-12);
  EXPECT_EQ(out[0]->ids, std::vector<int>{2});
  EXPECT_TRUE(out[0]->covariance.empty()) << "no covariance in, none given: nothing to compose";
  const auto pose = h.outputs_as<RigidTransform>("pose");
  ASSERT_EQ(pose.size(), 1u);
  EXPECT_EQ(pose[0]->from_frame, "r2/body");
  EXPECT_EQ(pose[0]->to_frame, "world");
  EXPECT_NEAR(pose[0]->translation[0], 2.0, 1e-12);

  // An IMU mounted turned on the body: its orientation is the IMU's, the body's is 90 deg less.
  h.push("observer", Packet::make(points_in("world", {{2, 1, 0}}, {1})));
  h.push("orientation", Packet::make(yaw_of("r2/imu", kPi / 2)));
  h.push("points", Packet::make(points_in("r2/cam", {{1, 0, 0}}, {2})));
  h.run_frame();
  const auto turned = h.outputs_as<Points3D>("points");
  ASSERT_EQ(turned.size(), 2u);
  EXPECT_NEAR(turned[1]->points[0].x, 3.2, 1e-12) << "body yaw 0: straight ahead along world x";
  EXPECT_NEAR(turned[1]->points[0].y, 1.0, 1e-12);

  // No robot 2 among the observer's points: no output, counted.
  h.push("observer", Packet::make(points_in("world", {{5, 5, 5}}, {0})));
  h.push("orientation", Packet::make(yaw_of("r2/body", 0)));
  h.push("points", Packet::make(points_in("r2/cam", {{1, 0, 0}}, {2})));
  h.run_frame();
  EXPECT_EQ(h.outputs_as<Points3D>("points").size(), 2u);
  h.close();
  EXPECT_EQ(h.metrics().values.at("linked_count"), 2);
  EXPECT_EQ(h.metrics().values.at("no_observer_count"), 1);
}

TEST(ChainLink, ComposesTheCovarianceOfMeasurementObserverAndAttitude) {
  ScratchDir dir;
  auto h = make_stage(kStage + "{body_frame: r2/body, observer_id: 1, attitude_sigma_deg: 1}\n", dir.path());
  const cv::Matx33d measured(4e-6, 0, 0, 0, 1e-6, 0, 0, 0, 1e-6);   // along the camera's x: 2 mm
  const cv::Matx33d observer(9e-6, 0, 0, 0, 9e-6, 0, 0, 0, 1e-6);   // 3 mm on the floor
  h.push("observer", Packet::make(points_in("world", {{0, 0, 0}}, {1}, {observer})));
  h.push("orientation", Packet::make(yaw_of("r2/body", kPi / 2)));
  h.push("points", Packet::make(points_in("r2/cam", {{0.8, 0, 0}}, {2}, {measured})));
  h.run_frame();
  const auto out = h.outputs_as<Points3D>("points");
  ASSERT_EQ(out.size(), 1u);
  ASSERT_EQ(out[0]->covariance.size(), 1u);
  const cv::Matx33d& c = out[0]->covariance[0];
  // The point is 1 m along world +y from robot 2: the camera's x turned to world y carries the
  // measurement's 4e-6 there; a 1 deg turn of robot 2 moves it along world x by 1 m * 1 deg.
  const double turn = std::pow(1.0 * kPi / 180.0, 2);
  EXPECT_NEAR(c(0, 0), 1e-6 + 9e-6 + turn, 1e-12);
  EXPECT_NEAR(c(1, 1), 4e-6 + 9e-6, 1e-12);
  EXPECT_NEAR(c(2, 2), 1e-6 + 1e-6 + turn, 1e-12) << "a tilt moves it vertically as much";
  EXPECT_NEAR(c(0, 1), 0.0, 1e-12);
}

// The master: at a known place, no observer; both at once is refused.
TEST(ChainLink, TheMasterSitsAtAKnownPlace) {
  ScratchDir dir;
  auto h = make_stage(kStage + "{body_frame: r2/body, known_position_m: [1, 2, 0]}\n", dir.path());
  h.push("orientation", Packet::make(yaw_of("r2/body", 0)));
  h.push("points", Packet::make(points_in("r2/cam", {{1, 0, 0}}, {1})));
  h.run_frame();
  const auto out = h.outputs_as<Points3D>("points");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0]->points[0].x, 2.2, 1e-12);
  EXPECT_NEAR(out[0]->points[0].y, 2.0, 1e-12);
  h.push("observer", Packet::make(points_in("world", {{0, 0, 0}}, {0})));
  h.push("orientation", Packet::make(yaw_of("r2/body", 0)));
  h.push("points", Packet::make(points_in("r2/cam", {{1, 0, 0}}, {1})));
  EXPECT_NE(error_of([&] { h.run_frame(); }).find("both known_position_m and an observer"), std::string::npos);

  auto unplaced = make_stage(kStage + "{body_frame: r2/body}\n", dir.path());
  unplaced.push("orientation", Packet::make(yaw_of("r2/body", 0)));
  unplaced.push("points", Packet::make(points_in("r2/cam", {{1, 0, 0}}, {1})));
  EXPECT_NE(error_of([&] { unplaced.run_frame(); }).find("place is unknown"), std::string::npos);
  EXPECT_NE(error_of([&] { make_stage(kStage + "{body_frame: r2/body, known_position_m: [1, 2]}\n", dir.path()); })
                .find("3 elements"),
            std::string::npos);
}

TEST(ChainLink, RefusesMismatchedFramesAndBadParameters) {
  ScratchDir dir;
  auto h = make_stage(kStage + "{body_frame: r2/body, observer_id: 1}\n", dir.path());
  h.push("observer", Packet::make(points_in("r2/cam", {{0, 0, 0}}, {1})));
  h.push("orientation", Packet::make(yaw_of("r2/body", 0)));
  h.push("points", Packet::make(points_in("r2/cam", {{1, 0, 0}}, {2})));
  const std::string observer = error_of([&] { h.run_frame(); });
  EXPECT_NE(observer.find("not target_frame 'world'"), std::string::npos) << observer;

  auto g = make_stage(kStage + "{body_frame: r2/body, observer_id: 1}\n", dir.path());
  g.push("observer", Packet::make(points_in("world", {{0, 0, 0}}, {1})));
  g.push("orientation", Packet::make(yaw_of("r9/imu", 0)));
  g.push("points", Packet::make(points_in("r2/cam", {{1, 0, 0}}, {2})));
  const std::string imu = error_of([&] { g.run_frame(); });
  EXPECT_NE(imu.find("'r9/imu'"), std::string::npos) << imu;

  EXPECT_NE(error_of([&] { make_stage(kStage + "{observer_id: 1}\n", dir.path()); }).find("body_frame"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_stage(kStage + "{body_frame: world}\n", dir.path()); }).find("must differ"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_stage(kStage + "{body_frame: r2/body, attitude_sigma_deg: -1}\n", dir.path()); })
                .find("attitude_sigma_deg"),
            std::string::npos);
}
