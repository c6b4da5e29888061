// sim.scene and sim.dataset_writer as stages: through the one-stage harness, as a pipeline would.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../stage_test_support.hpp"
#include "visionpipe/common/pfm.hpp"
#include "sim_test_util.hpp"
#include "truth.hpp"

namespace {

using namespace visionpipe;
using vp_test::ScratchDir;

const std::string kScene = sim_test::stereo_rig(200, 96, 72, 0.1) +
                           "fps: 25\n"
                           "frames: 3\n"
                           "water: {surface_z: 1}\n"
                           "objects:\n"
                           "  - {name: ball, type: sphere, radius: 0.1, trajectory: {type: waypoints, points: [[1, 0, 0], [1.1, 0, 0], [1.2, 0, 0]]}}\n"
                           "  - {name: wall, type: plane, pose: {position: [3, 0, 0], pitch_deg: -90}, material: {texture: {type: noise}}}\n";

visionpipe::testing::StageHarness scene_stage(const ScratchDir& dir, const std::string& params = "") {
  vp_test::write_text(dir / "scene.yaml", kScene);
  return vp_test::make_stage("stage: sim.scene\nparams: {scene: scene.yaml" + params + "}\n", dir.path());
}

TEST(SceneStage, EmitsEveryOutputPerFrameAndEnds) {
  ScratchDir dir;
  auto h = scene_stage(dir);
  int frames = 0;
  while (h.run_frame()) ++frames;
  EXPECT_EQ(frames, 3) << "the scene's frames";
  const auto images = h.outputs_as<Image>("image.1");
  ASSERT_EQ(images.size(), 3u);
  EXPECT_EQ(images[0]->camera, "right");
  EXPECT_EQ(images[0]->mat.type(), CV_8UC3);
  EXPECT_EQ(images[0]->mat.size(), cv::Size(96, 72));
  const auto depth = h.outputs_as<Image>("depth.0");
  ASSERT_EQ(depth.size(), 3u);
  EXPECT_EQ(depth[0]->mat.type(), CV_32FC1);
  // Frame 2: the ball (centre 1.2 m ahead, 0.05 m right of the left camera) seen at its centre pixel.
  const int centre_u = static_cast<int>(std::lround(47.5 + 200 * 0.05 / 1.2));
  EXPECT_NEAR(depth[2]->mat.at<float>(35, centre_u), 1.1, 0.002) << "front of the ball at 1.2 - 0.1 m";
  const auto disparity = h.outputs_as<Disparity>("disparity.0");
  ASSERT_EQ(disparity.size(), 3u);
  EXPECT_EQ(disparity[0]->camera, "left");
  EXPECT_NEAR(disparity[0]->values.at<float>(35, 47), 200 * 0.1 / depth[0]->mat.at<float>(35, 47), 1e-4);
  EXPECT_GE(disparity[0]->num_disparities, 200 * 0.1 / 0.9);
  const auto boxes = h.outputs_as<Detections>("boxes.0");
  ASSERT_EQ(boxes[0]->items.size(), 1u) << "the wall is not a target";
  EXPECT_EQ(boxes[0]->items[0].label_name, "ball");
  const auto positions = h.outputs_as<Points3D>("positions.0");
  EXPECT_EQ(positions[1]->frame, "left");
  EXPECT_NEAR(positions[1]->points[0].z, 1.1, 1e-12);
  EXPECT_NEAR(positions[1]->points[0].x, 0.05, 1e-12) << "the left camera sits at body y = +0.05";
  EXPECT_EQ(h.outputs_as<Points3D>("positions_world")[1]->points[0], cv::Point3d(1.1, 0, 0));
  EXPECT_EQ(h.outputs_as<RigidTransform>("rig_pose")[0]->to_frame, "world");
  EXPECT_NEAR(h.outputs_as<ImuSample>("imu")[0]->linear_acceleration[2], 9.80665, 1e-9);
  EXPECT_NEAR(h.outputs_as<Metrics>("environment")[0]->values.at("pressure_pa"), 101325 + 9806.65, 1e-6);
  EXPECT_EQ(h.outputs_as<sim::FrameTruth>("truth")[2]->frame, 2u);
  // Two cameras, one pair: the arrays have the scene's sizes (set in open).
  EXPECT_NE(vp_test::error_of([&] { h.outputs("image.2"); }).find("has 2 elements (set in open())"), std::string::npos);
  EXPECT_NE(vp_test::error_of([&] { h.outputs("disparity.1"); }).find("has 1 element (set in open())"), std::string::npos);
  EXPECT_NE(vp_test::error_of([&] { h.outputs("image"); }).find("is an array: ask for one element"), std::string::npos);
  EXPECT_EQ(h.outputs("image.1")[1].timestamp_ns(), 40'000'000) << "frame 1 at 25 fps";
  h.close();
  const Metrics m = h.metrics();
  EXPECT_EQ(m.values.at("frames_count"), 3);
  EXPECT_GT(m.values.at("antialiased_pixels_pct"), 0);
}

TEST(SceneStage, FramesAndSeedParams) {
  ScratchDir dir;
  auto h = scene_stage(dir, ", frames: 5, seed: 4, antialias: off");
  int frames = 0;
  while (h.run_frame()) ++frames;
  EXPECT_EQ(frames, 5);
}

// offset_object / offset_m move one object's whole trajectory (truth and image alike), for sweeps
// over a target's place; an unknown object is an error naming the scene's objects.
TEST(SceneStage, OffsetMovesOneObjectAndItsTruth) {
  ScratchDir dir;
  auto still = scene_stage(dir);
  auto moved = scene_stage(dir, ", offset_object: ball, offset_m: [0.5, 0, 0.02]");
  ASSERT_TRUE(still.run_frame());
  ASSERT_TRUE(moved.run_frame());
  const auto a = still.outputs_as<Points3D>("positions_world")[0]->points[0];
  const auto b = moved.outputs_as<Points3D>("positions_world")[0]->points[0];
  EXPECT_NEAR(b.x - a.x, 0.5, 1e-12);
  EXPECT_NEAR(b.y - a.y, 0.0, 1e-12);
  EXPECT_NEAR(b.z - a.z, 0.02, 1e-12);
  // The image follows: the ball's disparity drops with its distance (f B / Z: 200 * 0.1 / 1.5 px at its centre).
  const auto disparity = moved.outputs_as<Disparity>("disparity.0")[0];
  const int centre_u = static_cast<int>(std::lround(47.5 + 200 * 0.05 / 1.5));
  const int centre_v = static_cast<int>(std::lround(35.5 - 200 * 0.02 / 1.5));
  EXPECT_NEAR(disparity->values.at<float>(centre_v, centre_u), 200 * 0.1 / 1.4, 0.05);

  auto unknown = scene_stage(dir, ", offset_object: cube");
  const std::string message = vp_test::error_of([&] { unknown.run_frame(); });
  EXPECT_NE(message.find("offset_object 'cube'"), std::string::npos) << message;
  EXPECT_NE(message.find("objects: ball, wall"), std::string::npos) << message;
  const std::string bad = vp_test::error_of([&] { scene_stage(dir, ", offset_m: [1, 2]"); });
  EXPECT_NE(bad.find("offset_m"), std::string::npos) << bad;
}

// A scene whose rig drives (waypoints at t = 0 and 0.08 s = frame 2) past a box turned 20 deg, for
// the target poses in the body frame and the random start.
std::string driving_scene(const std::string& rig_trajectory) {
  std::string rig = sim_test::stereo_rig(200, 96, 72, 0.1);
  rig.insert(rig.find("  cameras:"), "  trajectory: " + rig_trajectory + "\n");
  return rig + "fps: 25\nframes: 3\nseed: 7\n"
               "objects:\n"
               "  - {name: ball, type: sphere, radius: 0.1, pose: {position: [1.5, 0.3, 0]}}\n"
               "  - {name: tray, type: box, size: [0.3, 0.2, 0.02], pose: {position: [1.6, -0.2, -0.1], yaw_deg: 20}}\n"
               "  - {name: wall, type: plane, pose: {position: [3, 0, 0], pitch_deg: -90}, material: {texture: {type: checker, size: 0.1}}}\n";
}
const std::string kDriving =
    "{type: waypoints, points: [{t: 0, position: [0, 0, 0], yaw_deg: 30}, {t: 0.08, position: [0.2, 0, 0], yaw_deg: 10}]}";

visionpipe::testing::StageHarness driving_stage(const ScratchDir& dir, const std::string& params = "",
                                                const std::string& trajectory = kDriving) {
  vp_test::write_text(dir / "driving.yaml", driving_scene(trajectory));
  return vp_test::make_stage("stage: sim.scene\nparams: {scene: driving.yaml" + params + "}\n", dir.path());
}

// target_pose_body.k: object k (its index in the file, as box labels and position ids) in the body
// frame; the box's yaw seen from the robot is its own less the robot's.
TEST(SceneStage, TargetPosesInTheBodyFrame) {
  ScratchDir dir;
  auto h = driving_stage(dir);
  ASSERT_TRUE(h.run_frame());
  const auto tray = h.outputs_as<RigidTransform>("target_pose_body.1");
  ASSERT_EQ(tray.size(), 1u);
  EXPECT_EQ(tray[0]->from_frame, "tray");
  EXPECT_EQ(tray[0]->to_frame, "body");
  const double yaw_deg = std::atan2(tray[0]->rotation(1, 0), tray[0]->rotation(0, 0)) * 180 / M_PI;
  EXPECT_NEAR(yaw_deg, 20.0 - 30.0, 1e-9);
  EXPECT_NEAR(tray[0]->rotation(2, 2), 1.0, 1e-12) << "both level";
  // The origin agrees with positions_body (the same truth, two ports).
  const auto body = h.outputs_as<Points3D>("positions_body")[0];
  ASSERT_EQ(body->ids, (std::vector<int>{0, 1}));
  EXPECT_NEAR(cv::norm(cv::Vec3d(body->points[1].x, body->points[1].y, body->points[1].z) - tray[0]->translation), 0, 1e-12);
  EXPECT_EQ(h.outputs_as<RigidTransform>("target_pose_body.0")[0]->from_frame, "ball");
  EXPECT_TRUE(h.outputs("target_pose_body.2").empty()) << "a plane is no target";
  EXPECT_NE(vp_test::error_of([&] { h.outputs("target_pose_body.3"); }).find("has 3 elements"), std::string::npos);
}

// start_jitter_m / start_yaw_jitter_deg: the first waypoint moves within the jitter, by the seed:
// another seed, another start; the same seed, the same frames bit for bit; the rest of the path
// (frame 2 = the second waypoint) stays.
TEST(SceneStage, RandomStartMovesTheFirstWaypointBySeed) {
  ScratchDir dir;
  const std::string jitter = ", start_jitter_m: [0.3, 0.2, 0], start_yaw_jitter_deg: 15";
  const auto run = [&](const std::string& params) {
    auto h = driving_stage(dir, params);
    while (h.run_frame()) {}
    return h;
  };
  auto plain = run("");
  auto a = run(jitter + ", seed: 11");
  auto a_again = run(jitter + ", seed: 11");
  auto b = run(jitter + ", seed: 12");
  const auto pose = [](visionpipe::testing::StageHarness& h, size_t frame) { return *h.outputs_as<RigidTransform>("rig_pose")[frame]; };
  const auto yaw_deg = [](const RigidTransform& t) { return std::atan2(t.rotation(1, 0), t.rotation(0, 0)) * 180 / M_PI; };
  for (auto* h : {&a, &b}) {
    const RigidTransform start = pose(*h, 0);
    EXPECT_LE(std::abs(start.translation[0]), 0.3);
    EXPECT_LE(std::abs(start.translation[1]), 0.2);
    EXPECT_EQ(start.translation[2], 0.0) << "no z jitter asked";
    EXPECT_LE(std::abs(yaw_deg(start) - 30.0), 15.0 + 1e-9);
    EXPECT_GT(cv::norm(start.translation - pose(plain, 0).translation), 1e-3) << "the start moved";
    // The second waypoint (frame 2) is where it was.
    EXPECT_NEAR(cv::norm(pose(*h, 2).translation - pose(plain, 2).translation), 0, 1e-12);
    EXPECT_NEAR(yaw_deg(pose(*h, 2)), 10.0, 1e-9);
  }
  EXPECT_GT(cv::norm(pose(a, 0).translation - pose(b, 0).translation), 1e-3) << "another seed, another start";
  EXPECT_GT(std::abs(yaw_deg(pose(a, 0)) - yaw_deg(pose(b, 0))), 1e-3);
  for (size_t frame = 0; frame < 3; ++frame) {
    const cv::Mat x = a.outputs_as<Image>("image.0")[frame]->mat, y = a_again.outputs_as<Image>("image.0")[frame]->mat;
    EXPECT_EQ(cv::norm(x, y, cv::NORM_INF), 0.0) << "the same seed, the same frame " << frame;
  }
  EXPECT_GT(cv::norm(a.outputs_as<Image>("image.0")[0]->mat, b.outputs_as<Image>("image.0")[0]->mat, cv::NORM_INF), 0.0);

  // Other trajectories refuse a jitter; a wrong size or a negative one is refused before open.
  auto fixed = driving_stage(dir, jitter, "{type: circle, center: [0, 0, 0], radius: 0.5, turns: 0.1}");
  const std::string message = vp_test::error_of([&] { fixed.run_frame(); });
  EXPECT_NE(message.find("start_jitter_m"), std::string::npos) << message;
  EXPECT_NE(message.find("no `waypoints` trajectory"), std::string::npos) << message;
  EXPECT_NE(vp_test::error_of([&] { driving_stage(dir, ", start_jitter_m: [0.1, 0.1]"); }).find("start_jitter_m"), std::string::npos);
  EXPECT_NE(vp_test::error_of([&] { driving_stage(dir, ", start_jitter_m: [-0.1, 0, 0]"); }).find("start_jitter_m"), std::string::npos);
  EXPECT_NE(vp_test::error_of([&] { driving_stage(dir, ", start_yaw_jitter_deg: 200"); }).find("start_yaw_jitter_deg"), std::string::npos);
}

// body_object: the rig rides on a robot of the scene (one scene, one sim.scene per observer): the
// body follows the robot's trajectory, the robot is no target, the truth is from its place; the
// frame_prefix names every frame the scene gives; wobble_object rocks an object; mistakes named.
TEST(SceneStage, RigRidesOnAnObjectWithPrefixedFrames) {
  ScratchDir dir;
  std::string scene = sim_test::stereo_rig(200, 96, 72, 0.1) +
                      "fps: 25\nframes: 2\n"
                      "objects:\n"
                      "  - {name: robot_a, type: sphere, radius: 0.05, trajectory: {type: waypoints, points: "
                      "[{position: [0, 0, 0], yaw_deg: 90}, {position: [0, 0.1, 0], yaw_deg: 90}]}}\n"
                      "  - {name: robot_b, type: sphere, radius: 0.1, pose: {position: [0, 1.5, 0]}}\n";
  vp_test::write_text(dir / "robots.yaml", scene);
  auto h = vp_test::make_stage(
      "stage: sim.scene\nparams: {scene: robots.yaml, body_object: robot_a, frame_prefix: a/}\n", dir.path());
  ASSERT_TRUE(h.run_frame());
  ASSERT_TRUE(h.run_frame());
  const auto pose = h.outputs_as<RigidTransform>("rig_pose");
  ASSERT_EQ(pose.size(), 2u);
  EXPECT_EQ(pose[1]->from_frame, "a/body");
  EXPECT_NEAR(pose[1]->translation[1], 0.1, 1e-12) << "the body is robot_a, at its second waypoint";
  const auto body = h.outputs_as<Points3D>("positions_body");
  EXPECT_EQ(body[1]->frame, "a/body");
  ASSERT_EQ(body[1]->ids, std::vector<int>{1}) << "robot_a observes; only robot_b is a target";
  EXPECT_NEAR(body[1]->points[0].x, 1.4, 1e-12) << "robot_b 1.4 m ahead of robot_a, which faces +y";
  EXPECT_NEAR(body[1]->points[0].y, 0.0, 1e-12);
  const auto boxes = h.outputs_as<Detections>("boxes.0");
  EXPECT_EQ(boxes[1]->camera, "a/left");
  ASSERT_EQ(boxes[1]->items.size(), 1u);
  EXPECT_EQ(boxes[1]->items[0].label, 1) << "robot_b in robot_a's view";
  EXPECT_EQ(h.outputs_as<Points3D>("positions.0")[1]->frame, "a/left");
  EXPECT_EQ(h.outputs_as<ImuSample>("imu")[1]->frame, "a/body");

  // Rocking: robot_a rolls (and, a 2.1 rad phase later, pitches), so the body's z axis tilts.
  auto rocking = vp_test::make_stage(
      "stage: sim.scene\nparams: {scene: robots.yaml, body_object: robot_a, wobble_object: robot_a, "
      "wobble_deg: [10, 0, 0], wobble_period_s: 0.16}\n", dir.path());
  ASSERT_TRUE(rocking.run_frame());
  ASSERT_TRUE(rocking.run_frame());  // t = 0.04 s: a quarter period, the roll's peak
  const auto tilted = rocking.outputs_as<RigidTransform>("rig_pose")[1];
  EXPECT_NEAR(std::acos(tilted->rotation(2, 2)) * 180 / M_PI, 10.0, 1e-6);

  const auto refused = [&](const std::string& params) {
    auto bad = vp_test::make_stage("stage: sim.scene\nparams: {scene: robots.yaml" + params + "}\n", dir.path());
    return vp_test::error_of([&] { bad.run_frame(); });
  };
  const std::string unknown = refused(", body_object: robot_c");
  EXPECT_NE(unknown.find("body_object 'robot_c'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("objects: robot_a, robot_b"), std::string::npos) << unknown;
  EXPECT_NE(refused(", wobble_object: robot_c").find("wobble_object 'robot_c'"), std::string::npos);
  // A rig with a pose of its own would be silently replaced: refused.
  std::string posed = scene;
  posed.insert(posed.find("  cameras:"), "  pose: {position: [1, 0, 0]}\n");
  vp_test::write_text(dir / "robots.yaml", posed);
  const std::string own = refused(", body_object: robot_a");
  EXPECT_NE(own.find("pose or trajectory of its own"), std::string::npos) << own;
}

TEST(SceneStage, BadParamsAreRejectedBeforeOpen) {
  ScratchDir dir;
  const std::string message = vp_test::error_of([&] { scene_stage(dir, ", samples: 1"); });
  EXPECT_NE(message.find("samples"), std::string::npos) << message;
  const std::string missing = vp_test::error_of([&] { vp_test::make_stage("stage: sim.scene\nparams: {}\n", dir.path()); });
  EXPECT_NE(missing.find("scene"), std::string::npos) << missing;
}

TEST(SceneStage, BadScenarioFailsInOpenWithFileAndLine) {
  ScratchDir dir;
  vp_test::write_text(dir / "bad.yaml", "rig:\n  cameras:\n    - {name: c, intrinsics: {fx: 1, fy: 1, cx: 0, cy: 0, width: 4, height: 4}}\n"
                                        "objects:\n  - {name: cone, type: cone}\n");
  auto h = vp_test::make_stage("stage: sim.scene\nparams: {scene: bad.yaml}\n", dir.path());
  const std::string message = vp_test::error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find((dir / "bad.yaml").string() + ":5:"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown object type 'cone'"), std::string::npos) << message;
}

TEST(SceneStage, FullSizeStaticTargetFrame) {
  // Size is the point here: one 2448 x 2048 pair of the shipped scenario 1.
  ScratchDir dir;
  auto h = vp_test::make_stage(std::string("stage: sim.scene\nparams: {scene: ") + VISIONPIPE_SOURCE_DIR +
                                   "/share/scenes/static_target.yaml, frames: 1}\n",
                               dir.path());
  ASSERT_TRUE(h.run_frame());
  const auto left = h.outputs_as<Image>("image.0");
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0]->mat.size(), cv::Size(2448, 2048));
  const auto boxes = h.outputs_as<Detections>("boxes.1");
  ASSERT_FALSE(boxes[0]->items.empty());
  EXPECT_EQ(boxes[0]->items[0].label_name, "ball");
  // The 40 mm ball 0.7 m ahead and 151.25 mm to the left of the right camera: its horizontal extent
  // is f (tan(theta + alpha) - tan(theta - alpha)), about 204 px.
  const double theta = std::atan(0.15125 / 0.7), alpha = std::asin(0.02 / std::hypot(0.7, 0.15125));
  EXPECT_NEAR(boxes[0]->items[0].box.width, 3478.26 * (std::tan(theta + alpha) - std::tan(theta - alpha)), 1.01);
}

// No camera limit: a ring of 12 cameras, 30 degrees apart, around a ball 1 m ahead of camera 0;
// every camera is one element of each per-camera array.
TEST(SceneStage, ARingOfTwelveCamerasIsTwelveElements) {
  ScratchDir dir;
  std::string scene = "frames: 1\nrig:\n  cameras:\n";
  for (int k = 0; k < 12; ++k)
    scene += "    - {name: cam" + std::to_string(k) +
             ", intrinsics: {fx: 40, fy: 40, cx: 15.5, cy: 11.5, width: 32, height: 24}, pose: {position: [0, 0, 0], yaw_deg: " +
             std::to_string(30 * k) + "}}\n";
  scene += "objects:\n  - {name: ball, type: sphere, radius: 0.1, pose: {position: [1, 0, 0]}}\n";
  vp_test::write_text(dir / "ring.yaml", scene);
  auto h = vp_test::make_stage("stage: sim.scene\nparams: {scene: ring.yaml}\n", dir.path());
  ASSERT_TRUE(h.run_frame());
  for (int k = 0; k < 12; ++k) {
    const std::string element = "." + std::to_string(k);
    ASSERT_EQ(h.outputs("image" + element).size(), 1u) << k;
    EXPECT_EQ(h.outputs_as<Image>("image" + element)[0]->camera, "cam" + std::to_string(k));
    const auto boxes = h.outputs_as<Detections>("boxes" + element)[0];
    EXPECT_EQ(boxes->items.size(), k == 0 ? 1u : 0u) << "only camera 0 faces the ball; camera " << k;
    // The ball's centre in camera k's optical frame: x right, z forward, at yaw 30k degrees.
    const cv::Point3d p = h.outputs_as<Points3D>("positions" + element)[0]->points[0];
    const double yaw = 30.0 * k * M_PI / 180;
    EXPECT_NEAR(p.z, std::cos(yaw), 1e-9) << k;
    EXPECT_NEAR(p.x, std::sin(yaw), 1e-9) << k;
  }
  EXPECT_NE(vp_test::error_of([&] { h.outputs("image.12"); }).find("has 12 elements"), std::string::npos);
  EXPECT_NE(vp_test::error_of([&] { h.outputs("disparity.0"); }).find("has 0 elements"), std::string::npos)
      << "no stereo pairs";
}

TEST(DatasetWriter, WritesImagesPfmAndJson) {
  ScratchDir dir;
  auto scene = scene_stage(dir);
  auto writer = vp_test::make_stage("stage: sim.dataset_writer\nparams: {directory: data, png_compression: 1}\n", dir.path());
  while (scene.run_frame()) {
    const size_t f = scene.frames_run() - 1;
    writer.push("truth", scene.outputs("truth")[f]);
    writer.push("image", scene.outputs("image.0")[f]);
    writer.push("image", scene.outputs("image.1")[f]);
    writer.push("depth", scene.outputs("depth.0")[f]);
    writer.push("disparity", scene.outputs("disparity.0")[f]);
    ASSERT_TRUE(writer.run_frame());
  }
  writer.close();
  const auto root = dir / "data";
  EXPECT_EQ(vp_test::entries(root), (std::vector<std::string>{"dataset.json", "depth", "disparity", "images", "truth"}));
  EXPECT_EQ(vp_test::entries(root / "images" / "left"), (std::vector<std::string>{"000000.png", "000001.png", "000002.png"}));
  const cv::Mat png = cv::imread((root / "images" / "right" / "000001.png").string(), cv::IMREAD_UNCHANGED);
  const auto& image = scene.outputs_as<Image>("image.1")[1]->mat;
  ASSERT_EQ(png.size(), image.size());
  EXPECT_EQ(cv::norm(png, image, cv::NORM_INF), 0.0) << "PNG is lossless";
  const cv::Mat disparity = visionpipe::common::read_pfm(root / "disparity" / "left_right" / "000002.pfm");
  const auto& expected = scene.outputs_as<Disparity>("disparity.0")[2]->values;
  ASSERT_EQ(disparity.size(), expected.size());
  EXPECT_EQ(std::memcmp(disparity.data, expected.data, expected.total() * sizeof(float)), 0) << "PFM keeps every bit";
  const cv::Mat depth_cv = cv::imread((root / "depth" / "left" / "000000.pfm").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(depth_cv.empty()) << "OpenCV reads our PFM";
  EXPECT_EQ(cv::norm(depth_cv, scene.outputs_as<Image>("depth.0")[0]->mat, cv::NORM_INF), 0.0) << "same orientation";

  const auto calibration = nlohmann::json::parse(vp_test::read_text(root / "dataset.json"));
  EXPECT_EQ(calibration["frames"], 3);
  EXPECT_EQ(calibration["cameras"][1]["name"], "right");
  EXPECT_DOUBLE_EQ(calibration["pairs"][0]["baseline_m"].get<double>(), 0.1);
  const auto truth = nlohmann::json::parse(vp_test::read_text(root / "truth" / "000001.json"));
  EXPECT_EQ(truth["frame"], 1);
  EXPECT_DOUBLE_EQ(truth["objects"][0]["position_world"][0].get<double>(), 1.1);
  EXPECT_EQ(truth["objects"][0]["cameras"]["left"]["box"].size(), 4u);
  EXPECT_NEAR(truth["pressure_pa"].get<double>(), 101325 + 9806.65, 1e-6);
  EXPECT_EQ(writer.metrics().values.at("frames_count"), 3);
}

TEST(DatasetWriter, RefusesInputsTheRigDoesNotHave) {
  ScratchDir dir;
  auto scene = scene_stage(dir);
  ASSERT_TRUE(scene.run_frame());
  auto writer = vp_test::make_stage("stage: sim.dataset_writer\nparams: {directory: data}\n", dir.path());
  writer.push("truth", scene.outputs("truth")[0]);
  for (int k = 0; k < 3; ++k) writer.push("image", scene.outputs("image.0")[0]);  // connections 0, 1, 2
  const std::string message = vp_test::error_of([&] { writer.run_frame(); });
  EXPECT_NE(message.find("image[2] has a packet but the scene has only 2 camera(s)"), std::string::npos) << message;
}

}  // namespace
