// The four shipped scenarios: geometry as the issue specifies it, and each renders what it should
// (at reduced resolution where size is not the point).
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "scene.hpp"
#include "sim_test_util.hpp"
#include "simulator.hpp"

namespace {

using namespace visionpipe::sim;
constexpr double kDeg = M_PI / 180.0;

Scene shipped(const std::string& name) { return load_scene("share/scenes/" + name + ".yaml"); }

double distance(const cv::Point3d& a, const cv::Point3d& b) { return cv::norm(a - b); }

const ObjectTruth& object(const FrameTruth& t, const std::string& name) {
  for (const auto& o : t.objects)
    if (o.name == name) return o;
  throw std::runtime_error("no target " + name);
}

TEST(Scenario, StaticTarget) {
  Scene scene = shipped("static_target");
  ASSERT_EQ(scene.cameras.size(), 2u);
  for (const auto& c : scene.cameras) {
    EXPECT_EQ(c.model.width, 2448);
    EXPECT_EQ(c.model.height, 2048);
    EXPECT_NEAR(c.model.fx, 12.0 / 0.00345, 0.01) << "12 mm lens, 3.45 um pixels";
  }
  ASSERT_EQ(scene.pairs.size(), 1u);
  EXPECT_NEAR(scene.pairs[0].baseline, 0.100, 1e-12);
  const int ball = scene.find_object("ball");
  ASSERT_GE(ball, 0);
  EXPECT_DOUBLE_EQ(scene.objects[ball].radius, 0.020) << "40 mm ball";
  EXPECT_EQ(scene.frames, 10);
  EXPECT_GE(scene.find_object("cup"), 0);

  sim_test::scale_cameras(scene, 0.25);  // 612 x 512 keeps the test fast; geometry is unchanged
  const Simulator sim(std::move(scene), RenderSettings{});
  cv::Point3d previous;
  for (int frame = 0; frame < 10; ++frame) {
    const FramePoses poses = sim.poses(frame);
    const SimFrame* rendered = nullptr;
    SimFrame f;
    if (frame == 0 || frame == 9) {
      f = sim.render(frame);
      rendered = &f;
    }
    const cv::Point3d in_left = to_cv(poses.optical_to_world[0].inverse().apply(poses.object_to_world[ball].translation));
    const cv::Point3d in_right = to_cv(poses.optical_to_world[1].inverse().apply(poses.object_to_world[ball].translation));
    EXPECT_NEAR(in_left.z, 0.700, 1e-12) << "700 mm in front";
    EXPECT_NEAR(in_right.x, in_left.x - 0.100, 1e-12) << "100 mm baseline";
    const cv::Point3d world = to_cv(poses.object_to_world[ball].translation);
    if (frame > 0) {
      EXPECT_NEAR(distance(world, previous), 0.0225, 1e-12) << "positions 22.5 mm apart";
    }
    previous = world;
    if (rendered) {
      const ObjectTruth& b = object(rendered->truth, "ball");
      ASSERT_TRUE(b.box[0] && b.box[1]) << "the ball is seen by both cameras at frame " << frame;
      const cv::Point2d c = *b.center_px[0];
      const float d = rendered->disparities[0].at<float>(static_cast<int>(std::lround(c.y)), static_cast<int>(std::lround(c.x)));
      EXPECT_NEAR(d, sim.scene().cameras[0].model.fx * 0.1 / 0.68, 0.3) << "front of the ball, about 0.68 m";
      EXPECT_TRUE(object(rendered->truth, "cup").box[0]) << "the cup is in view behind";
    }
  }
}

TEST(Scenario, PanoramicRobot) {
  Scene scene = shipped("panoramic_robot");
  ASSERT_EQ(scene.cameras.size(), 8u);
  ASSERT_EQ(scene.pairs.size(), 4u);
  for (const auto& c : scene.cameras) {
    EXPECT_NEAR(2 * std::atan(c.model.width / 2.0 / c.model.fx) / kDeg, 130.0, 0.1);
    EXPECT_NEAR(2 * std::atan(c.model.height / 2.0 / c.model.fy) / kDeg, 90.0, 0.1);
  }
  const int target = scene.find_object("target_robot");
  ASSERT_GE(target, 0);
  EXPECT_DOUBLE_EQ(scene.objects[target].radius, 0.15) << "300 mm sphere";
  EXPECT_EQ(scene.frames, 160);

  sim_test::scale_cameras(scene, 0.25);
  const Simulator sim(std::move(scene), RenderSettings{});
  // Pair k faces yaw 90k deg: the heading of its left camera's optical axis.
  for (int k = 0; k < 4; ++k) {
    const Pose left = sim.poses(0).optical_to_world[2 * k];
    const Vec3 axis = left.rotation.column(2);
    EXPECT_NEAR(std::remainder(std::atan2(axis.y, axis.x) - 90.0 * k * kDeg, 2 * M_PI), 0.0, 1e-9) << "pair " << k;
    std::set<std::pair<double, double>> positions;
    for (int frame = 20 * k; frame < 20 * k + 20; ++frame) {
      const Vec3 p = sim.poses(frame).object_to_world[target].translation;
      const double ahead = p.x * axis.x + p.y * axis.y, lateral = -p.x * axis.y + p.y * axis.x;
      EXPECT_GE(ahead, 1.25 - 1e-12);
      EXPECT_LE(ahead, 1.75 + 1e-12);
      EXPECT_LE(std::abs(lateral), 0.25 + 1e-12);
      positions.insert({p.x, p.y});
    }
    EXPECT_EQ(positions.size(), 20u) << "20 random positions in front of pair " << k;
  }
  double turned = 0;
  for (int frame = 80; frame < 160; ++frame) {
    const Vec3 a = sim.poses(frame).object_to_world[target].translation;
    const Vec3 b = sim.poses(frame + 1).object_to_world[target].translation;
    EXPECT_NEAR(std::hypot(a.x, a.y), 1.5, 1e-12);
    turned += std::remainder(std::atan2(b.y, b.x) - std::atan2(a.y, a.x), 2 * M_PI);
  }
  EXPECT_NEAR(turned, 4 * M_PI, 1e-9) << "circles the robot twice";
  const SimFrame f = sim.render(25);  // in front of pair 1
  const ObjectTruth& t = object(f.truth, "target_robot");
  EXPECT_TRUE(t.box[2] && t.box[3]) << "seen by pair 1";
  EXPECT_FALSE(t.box[6] || t.box[7]) << "not by pair 3, facing away";
}

TEST(Scenario, CooperativeRobots) {
  Scene scene = shipped("cooperative_robots");
  for (const char* name : {"a", "b", "c"}) {
    const int i = scene.find_object(name);
    ASSERT_GE(i, 0);
    EXPECT_DOUBLE_EQ(scene.objects[i].radius, 0.175) << "350 mm robots";
  }
  ASSERT_EQ(scene.cameras.size(), 3u);
  EXPECT_TRUE(scene.photometric.underwater);
  EXPECT_EQ(scene.frames, 251);
  sim_test::scale_cameras(scene, 0.25);
  const Simulator sim(std::move(scene), RenderSettings{});
  const SimFrame first = sim.render(0);
  const auto& a = object(first.truth, "a").position_world;
  const auto& b = object(first.truth, "b").position_world;
  const auto& c = object(first.truth, "c").position_world;
  // Gaps between shells of 30, 30 and 50 cm (see the scenario file about "obtuse").
  EXPECT_NEAR(distance(a, b) - 0.35, 0.30, 1e-6);
  EXPECT_NEAR(distance(b, c) - 0.35, 0.30, 1e-6);
  EXPECT_NEAR(distance(a, c) - 0.35, 0.50, 1e-6);
  EXPECT_NEAR(first.truth.imu.yaw / kDeg, 31.0, 0.5);
  EXPECT_TRUE(first.truth.underwater);
  EXPECT_NEAR(first.truth.pressure_pa, 101325 + 1000 * 9.80665 * 0.6, 1e-6);
  double max_roll = 0, max_pitch = 0;
  for (int frame = 0; frame <= 250; frame += 5) {
    const Pose body = sim.poses(frame).body_to_world;
    const Vec3 rpy = rpy_from_rotation(body.rotation);
    max_roll = std::max(max_roll, std::abs(rpy.x));
    max_pitch = std::max(max_pitch, std::abs(rpy.y));
    if (frame == 250) {
      EXPECT_NEAR(rpy.z / kDeg, 138.0, 0.5) << "yaw at 25 s";
    }
  }
  EXPECT_GT(max_roll / kDeg, 1.0) << "small roll/pitch wobble";
  EXPECT_LE(max_roll / kDeg, 3.0 + 1e-9);
  EXPECT_GT(max_pitch / kDeg, 0.5);
  EXPECT_LE(max_pitch / kDeg, 2.0 + 0.1);
  // RGB-D: colour and a dense depth map on every robot; robot b's camera sees robot a.
  for (const auto& view : first.views) {
    EXPECT_EQ(view.image.type(), CV_8UC3);
    EXPECT_EQ(cv::countNonZero(view.depth > 0), static_cast<int>(view.depth.total())) << "the pool surrounds them";
  }
  EXPECT_TRUE(object(first.truth, "a").box[0]);
}

TEST(Scenario, ServiceRobot) {
  Scene scene = shipped("service_robot");
  ASSERT_EQ(scene.cameras.size(), 3u);
  ASSERT_EQ(scene.pairs.size(), 1u);
  EXPECT_NEAR(scene.pairs[0].baseline, 0.12, 1e-12);
  const int ceiling = scene.find_camera("ceiling");
  ASSERT_GE(ceiling, 0);
  EXPECT_EQ(scene.cameras[ceiling].mount.kind, Mount::Kind::kWorld);
  sim_test::scale_cameras(scene, 0.5);
  const Simulator sim(std::move(scene), RenderSettings{});
  const FramePoses poses = sim.poses(0);
  const Vec3 down = poses.optical_to_world[ceiling].rotation.column(2);
  EXPECT_NEAR(down.z, -1.0, 1e-12) << "the ceiling camera looks straight down";
  const SimFrame last = sim.render(49);
  EXPECT_TRUE(object(last.truth, "head_mark").box[ceiling]) << "the ceiling camera sees the head mark";
  EXPECT_TRUE(object(last.truth, "plate_mark").box[0]) << "the head's left camera sees the plate mark";
  EXPECT_TRUE(object(last.truth, "plate_mark").box[1]);
  // Colour marks are colour: the plate mark's pixels in the left view are green.
  const cv::Rect box = *object(last.truth, "plate_mark").box[0];
  const cv::Vec3b centre = last.views[0].image.at<cv::Vec3b>(box.y + box.height / 2, box.x + box.width / 2);
  EXPECT_GT(centre[1], centre[0] + 60);
  EXPECT_GT(centre[1], centre[2] + 60);
}

}  // namespace
