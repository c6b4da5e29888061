// geometry.object_angle through the one-stage harness: a rectangle drawn as a camera looking
// straight down sees it (its angle known exactly), the service-robot scene's plate seen by the
// tilted head camera (the renderer's truth), the dominant family's circular mean, and bad
// parameters and inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include <opencv2/imgproc.hpp>

#include "../stage_test_support.hpp"
#include "edge_angles.hpp"

namespace {

using namespace vp_test;
using visionpipe::Detection;
using visionpipe::Detections;
using visionpipe::Image;
using visionpipe::Points3D;
using visionpipe::Scalar;
using visionpipe::geometry::dominant_mean_angle;

constexpr double kF = 400, kCx = 319.5, kCy = 239.5, kHeight = 1.0;  // camera 1 m above the plane
const std::string kRig =
    "rig:\n  cameras:\n    - {name: down, intrinsics: {fx: 400, fy: 400, cx: 319.5, cy: 239.5, width: 640, height: 480}}\n";
// Straight down from (0, 0, 1) of the body: optical x = -body y, optical y = -body x (image top = body +x).
const std::string kDown = "frames:\n  - {child: down, parent: body, translation: [0, 0, 1], rpy_deg: [180, 0, -90]}\n";

cv::Point2d pixel_of(double x, double y) { return {kCx + kF * -y / kHeight, kCy + kF * -x / kHeight}; }

struct Drawn {
  Image image;
  Detections region;
  Points3D point;
};

// A 0.30 x 0.20 m light rectangle turned yaw_deg about body z, centred at (cx, cy) on the floor of
// the body frame, on a dark background; its region is its bounding box.
Drawn rectangle(double yaw_deg, double cx = 0.05, double cy = -0.02) {
  const double a = yaw_deg * M_PI / 180, c = std::cos(a), s = std::sin(a);
  std::vector<cv::Point> corners;
  std::vector<cv::Point2d> exact;
  for (const auto& [u, v] : {std::pair{0.15, 0.10}, {-0.15, 0.10}, {-0.15, -0.10}, {0.15, -0.10}}) {
    const cv::Point2d p = pixel_of(cx + c * u - s * v, cy + s * u + c * v);
    exact.push_back(p);
    corners.emplace_back(static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16)));
  }
  Drawn d;
  d.image.mat = cv::Mat(480, 640, CV_8UC3, cv::Scalar(60, 70, 80));
  d.image.camera = "down";
  cv::fillConvexPoly(d.image.mat, corners, cv::Scalar(235, 235, 240), cv::LINE_AA, 4);
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const cv::Point2d& p : exact) {
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  const cv::Rect2d box(x0, y0, x1 - x0, y1 - y0);
  d.region.camera = "down";
  d.region.image_size = {640, 480};
  d.region.items.push_back(Detection{box, 1.0, 8, "plate"});
  d.point = Points3D{{{cx, cy, 0.0}}, {8}, "body"};
  return d;
}

// One frame's inputs.
void feed(visionpipe::testing::StageHarness& h, const Drawn& d) {
  h.push("image", d.image);
  h.push("detections", d.region);
  h.push("points", d.point);
}

visionpipe::testing::StageHarness stage(const ScratchDir& dir, const std::string& params = "", const std::string& frames = kDown) {
  write_text(dir / "rig.yaml", kRig);
  return make_stage("stage: geometry.object_angle\nparams: {calibration: rig.yaml, camera: down, camera_frame: down, "
                    "target_frame: body" + params + "}\n" + frames, dir.path());
}

}  // namespace

// A camera straight down: the angle of the drawn rectangle, mod 90, to a tenth of a degree (the
// anti-aliased polygon's edges are straight to a fraction of a pixel over ~120 px; measured 0.04 deg).
TEST(ObjectAngle, RectangleSeenStraightDown) {
  ScratchDir dir;
  double worst = 0;
  for (const double yaw : {0.0, 12.0, 33.0, -20.0, 44.0, 75.0}) {
    SCOPED_TRACE(yaw);
    auto h = stage(dir, ", period_deg: 90");
    const Drawn d = rectangle(yaw);
    feed(h, d);
    h.run_frame();
    const auto angle = h.outputs_as<Scalar>("angle");
    ASSERT_EQ(angle.size(), 1u);
    EXPECT_EQ(angle[0]->unit, "deg");
    const double expected = std::remainder(yaw, 90.0);
    const double error = std::remainder(angle[0]->value - expected, 90.0);
    worst = std::max(worst, std::abs(error));
    EXPECT_NEAR(error, 0.0, 0.1) << "got " << angle[0]->value;
    EXPECT_GE(angle[0]->value, -45.0);
    EXPECT_LT(angle[0]->value, 45.0);
    h.close();
    const auto m = h.metrics().values;
    EXPECT_EQ(m.at("measured_count"), 1);
    EXPECT_GE(m.at("lines_kept_count"), 4) << "the four edges";
    EXPECT_GE(m.at("lines_found_count"), m.at("lines_kept_count"));
  }
  std::cout << "[ figures  ] drawn rectangle, straight down: largest angle error " << worst << " deg\n";
}

// Period 180: the long edges (0.30 m, twice 0.30 against twice 0.20 m) are the dominant family.
TEST(ObjectAngle, HalfTurnPeriodKeepsTheLongEdges) {
  ScratchDir dir;
  auto h = stage(dir, ", period_deg: 180");
  const Drawn d = rectangle(70);
  feed(h, d);
  h.run_frame();
  const auto angle = h.outputs_as<Scalar>("angle");
  ASSERT_EQ(angle.size(), 1u);
  EXPECT_NEAR(std::remainder(angle[0]->value - 70.0, 180.0), 0.0, 0.1) << angle[0]->value;
}

// The circular mean: 44 and -44 (mod 90) are 2 deg apart and average to -45 (= 45); a minority
// family far from the dominant one is dropped.
TEST(ObjectAngle, DominantFamilyCircularMean) {
  size_t kept = 0;
  const auto wrap_mean = dominant_mean_angle({{44, 1.0}, {-44, 1.0}, {10, 0.5}}, 90, 5, &kept);
  ASSERT_TRUE(wrap_mean);
  EXPECT_NEAR(std::abs(*wrap_mean), 45.0, 1e-9);
  EXPECT_EQ(kept, 2u);
  const auto weighted = dominant_mean_angle({{11, 3.0}, {14, 1.0}, {-60, 1.0}}, 180, 5, &kept);
  ASSERT_TRUE(weighted);
  EXPECT_NEAR(*weighted, 11.75, 0.01) << "length-weighted";
  EXPECT_EQ(kept, 2u);
  EXPECT_FALSE(dominant_mean_angle({}, 90, 5, &kept));
}

// No region of the label, or no point: no angle, counted; a frame is not an error.
TEST(ObjectAngle, NoRegionIsNoAngle) {
  ScratchDir dir;
  auto h = stage(dir, ", label: 3");
  const Drawn d = rectangle(10);
  feed(h, d);
  h.run_frame();
  EXPECT_TRUE(h.outputs("angle").empty());
  h.close();
  EXPECT_EQ(h.metrics().values.at("frames_without_region_count"), 1);
  EXPECT_EQ(h.metrics().values.at("measured_count"), 0);
}

namespace {

// The shipped service-robot scene with the robot parked at `pose` (one frame): the head's left
// camera, 30 deg down, sees the plate (object 8, 30 x 20 cm, turned 12 deg in the room).
std::string parked_scene(const std::string& pose) {
  std::string scene = read_text(fs::path(VISIONPIPE_SOURCE_DIR) / "share/scenes/service_robot.yaml");
  const size_t from = scene.find("  trajectory:\n    type: waypoints");
  const size_t to = scene.find("  cameras:");
  scene.replace(from, to - from, "  pose: " + pose + "\n");
  scene.replace(scene.find("frames: 50"), 10, "frames: 1");
  return scene;
}

// head_left in the body: at (0.13, 0.06, 1.20), optical axis 30 deg below the body's x.
const std::string kHeadLeft = "frames:\n  - {child: head_left, parent: body, translation: [0.13, 0.06, 1.20], rpy_deg: [-120, 0, -90]}\n";

}  // namespace

// The plate rendered by sim.scene, its region the renderer's box, its point the renderer's: the
// angle in the body frame against target_pose_body.8. The camera looks 30 deg down, so in the
// image the plate's right angles are not right angles and its edges' image angles are not its
// angle (the paper's phi + theta holds for a camera looking straight down); back-projected onto
// the plate's plane they agree with the truth. Measured: largest error 0.05 deg over the three
// parkings (the renderer is deterministic, so the figure is the same on every machine; the bound
// leaves room for another OpenCV's Canny); the issue asks for 1 deg.
TEST(ObjectAngle, RenderedPlateSeenByTheTiltedHeadCamera) {
  ScratchDir dir;
  double worst = 0;
  for (const auto& [pose, robot_yaw] : {std::pair{"{position: [2.2, 2.0, 0]}", 0.0},
                                        {"{position: [2.3, 1.9, 0], yaw_deg: 8}", 8.0},
                                        {"{position: [2.1, 2.15, 0], yaw_deg: -15}", -15.0}}) {
    SCOPED_TRACE(pose);
    write_text(dir / "parked.yaml", parked_scene(pose));
    auto scene = make_stage("stage: sim.scene\nparams: {scene: parked.yaml}\n", dir.path());
    ASSERT_TRUE(scene.run_frame());
    auto h = make_stage("stage: geometry.object_angle\nparams: {calibration: parked.yaml, camera: head_left, camera_frame: head_left, "
                        "target_frame: body, label: 8, point_id: 8, plane_offset_m: 0.0075}\n" + kHeadLeft, dir.path());
    h.push("image", scene.outputs("image.0")[0]);
    h.push("detections", scene.outputs("boxes.0")[0]);
    h.push("points", scene.outputs("positions.0")[0]);
    h.run_frame();
    const auto angle = h.outputs_as<Scalar>("angle");
    ASSERT_EQ(angle.size(), 1u);
    const auto truth = scene.outputs_as<visionpipe::RigidTransform>("target_pose_body.8")[0];
    const double truth_deg = std::atan2(truth->rotation(1, 0), truth->rotation(0, 0)) * 180 / M_PI;
    EXPECT_NEAR(truth_deg, 12.0 - robot_yaw, 1e-9);
    const double error = std::remainder(angle[0]->value - truth_deg, 90.0);
    worst = std::max(worst, std::abs(error));
    EXPECT_LT(std::abs(error), 0.25) << "got " << angle[0]->value << ", truth " << truth_deg;
    h.close();
    EXPECT_GE(h.metrics().values.at("lines_kept_count"), 3);
  }
  std::cout << "[ figures  ] rendered plate, head camera 30 deg down: largest angle error " << worst << " deg\n";
}

TEST(ObjectAngle, BadParametersAndInputsAreRefused) {
  ScratchDir dir;
  for (const auto& [params, key] : {std::pair{", period_deg: 45", "period_deg"}, {", canny_low: 200, canny_high: 100", "canny_low"},
                                    {", min_length_px: 0", "min_length_px"}, {", family_tolerance_deg: 60", "family_tolerance_deg"},
                                    {", target_frame: room", "target_frame"}}) {
    std::string all = params;
    const std::string message = error_of([&] {
      write_text(dir / "rig.yaml", kRig);
      make_stage("stage: geometry.object_angle\nparams: {calibration: rig.yaml, camera: down, camera_frame: down" +
                     (all.find("target_frame") == std::string::npos ? std::string(", target_frame: body") : std::string()) + all +
                     "}\n" + kDown,
                 dir.path());
    });
    EXPECT_NE(message.find(key), std::string::npos) << message;
  }
  // Open: a camera the file does not have.
  write_text(dir / "rig.yaml", kRig);
  auto unknown = make_stage("stage: geometry.object_angle\nparams: {calibration: rig.yaml, camera: up, camera_frame: down, "
                            "target_frame: body}\n" + kDown, dir.path());
  const Drawn d = rectangle(10);
  feed(unknown, d);
  const std::string camera = error_of([&] { unknown.run_frame(); });
  EXPECT_NE(camera.find("up"), std::string::npos) << camera;
  // Process: an image of another size than the camera's.
  auto h = stage(dir);
  Drawn small = rectangle(10);
  cv::resize(small.image.mat, small.image.mat, {320, 240});
  feed(h, small);
  const std::string size = error_of([&] { h.run_frame(); });
  EXPECT_NE(size.find("320x240"), std::string::npos) << size;
  // A point_id that is not among the points.
  auto ids = stage(dir, ", point_id: 5");
  feed(ids, d);
  const std::string id = error_of([&] { ids.run_frame(); });
  EXPECT_NE(id.find("point_id 5"), std::string::npos) << id;
}
