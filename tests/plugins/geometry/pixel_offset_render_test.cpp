// The pixel-offset method end to end on a rendered stereo pair (sim.scene): coarse Hough on the
// whole image, an ROI around it, Hough + edge fit inside each ROI (ROI-local centres), and
// geometry.triangulate_pixel_offset adding the ROI offsets back — against the scene's exact ball
// position.
//
// The scene is the static-target rig at a quarter of its resolution (640 x 512, f = 869.6 px,
// B = 0.1 m, ball radius 20 mm at 0.7 m, i.e. 24.8 px radius and 124 px disparity), to keep the
// test fast. Error bound, explained: the edge fit puts each centre within ~0.1 px on a rendered,
// antialiased edge (detect tests: 0.05 px on an exact edge); two independent centres give a
// disparity error of at most 0.2 px, i.e. dZ = Z²/(f·B)·dd = 0.49 / 86.96 · 0.2 ≈ 1.1 mm, and
// X, Y errors of Z/f · 0.1 px ≈ 0.08 mm. Without the sphere correction the ball comes out
// r²/Z = 0.57 mm too close on top of that (checked too).
#include <gtest/gtest.h>

#include <cstdio>

#include <visionpipe/geometry_types.hpp>

#include "../stage_test_support.hpp"

using visionpipe::Detections;
using visionpipe::Image;
using visionpipe::Packet;
using visionpipe::Points3D;
using visionpipe::Roi;
using visionpipe::StereoGeometry;
using vp_test::make_stage;
using vp_test::ScratchDir;

namespace {

constexpr double kFocal = 869.565, kCx = 319.5, kCy = 255.5, kBaseline = 0.1;

const char* kScene = R"(
name: static-target-small
fps: 10
frames: 3
seed: 1
background: [190, 200, 210]
light: {direction: [-0.4, 0.3, 0.87], ambient: 0.4, diffuse: 0.6}
rig:
  pose: {position: [0, 0, 0.30]}
  cameras:
    - {name: left, intrinsics: {fx: 869.565, fy: 869.565, cx: 319.5, cy: 255.5, width: 640, height: 512},
       pose: {position: [0, 0.05, 0]}}
    - {name: right, intrinsics: {fx: 869.565, fy: 869.565, cx: 319.5, cy: 255.5, width: 640, height: 512},
       pose: {position: [0, -0.05, 0]}}
  stereo_pairs: [{left: left, right: right}]
objects:
  - name: ball
    type: sphere
    radius: 0.020
    trajectory: {type: waypoints, points: [[0.7, 0.10125, 0.30], [0.7, 0.01125, 0.31], [0.75, -0.07875, 0.29]]}
    material: {color: [250, 130, 30], texture: {type: noise, color2: [200, 90, 20], scale: 0.004, octaves: 2}}
  - name: cup
    type: cylinder
    radius: 0.040
    height: 0.100
    pose: {position: [1.0, 0.12, 0.25]}
    target: false
    material: {color: [235, 235, 225], texture: {type: noise, color2: [150, 150, 170], scale: 0.01, octaves: 3}}
  - name: wall
    type: plane
    pose: {position: [1.5, 0, 0], pitch_deg: -90}
    material: {color: [210, 210, 200], texture: {type: noise, color2: [60, 70, 90], scale: 0.02, octaves: 4}}
)";

StereoGeometry small_rig() {
  StereoGeometry g;
  g.P1 = cv::Matx34d(kFocal, 0, kCx, 0, 0, kFocal, kCy, 0, 0, 0, 1, 0);
  g.P2 = cv::Matx34d(kFocal, 0, kCx, -kFocal * kBaseline, 0, kFocal, kCy, 0, 0, 0, 1, 0);
  g.baseline_m = kBaseline;
  g.focal_px = kFocal;
  g.principal_left = {kCx, kCy};
  g.principal_right = {kCx, kCy};
  g.image_size = {640, 512};
  g.frame = "left";  // the scene's cameras are already rectified: the left optical frame
  return g;
}

const char* kCoarse = R"(stage: detect.hough_circle
params: {channel: saturation, min_radius_px: 15, max_radius_px: 40, min_dist_px: 100, accumulator_threshold: 15,
         blur: gaussian, max_circles: 1, refine: none}
)";
const char* kRoi = "stage: detect.roi\nparams: {margin: 40, margin_unit: pct}\n";
const char* kFine = R"(stage: detect.hough_circle
params: {channel: saturation, min_radius_px: 15, max_radius_px: 40, min_dist_px: 100, accumulator_threshold: 15,
         blur: gaussian, max_circles: 1, refine: edge_fit, coordinates: roi}
)";

}  // namespace

TEST(PixelOffsetRendered, BallWithinTheExplainedBound) {
  ScratchDir dir;
  vp_test::write_text(dir / "scene.yaml", kScene);
  // Every harness lives to the end of the test: the packets passed between them hold code of the
  // plugins the harnesses loaded.
  auto scene = make_stage("stage: sim.scene\nparams: {scene: scene.yaml}\n", dir.path());
  auto coarse_left = make_stage(kCoarse, dir.path()), coarse_right = make_stage(kCoarse, dir.path());
  auto roi_left = make_stage(kRoi, dir.path()), roi_right = make_stage(kRoi, dir.path());
  auto fine_left = make_stage(kFine, dir.path()), fine_right = make_stage(kFine, dir.path());
  auto corrected = make_stage("stage: geometry.triangulate_pixel_offset\nparams: {sphere_radius_m: 0.02}\n", dir.path());
  auto plain = make_stage("stage: geometry.triangulate_pixel_offset\n", dir.path());

  const StereoGeometry geometry = small_rig();
  int frames = 0;
  while (scene.run_frame()) {
    const size_t k = static_cast<size_t>(frames++);
    const Packet left = scene.outputs("image.0").at(k), right = scene.outputs("image.1").at(k);
    const auto chain = [&](visionpipe::testing::StageHarness& coarse, visionpipe::testing::StageHarness& roi,
                           visionpipe::testing::StageHarness& fine, const Packet& image) {
      coarse.push("image", image);
      coarse.run_frame();
      roi.push("image", image);
      roi.push("detections", coarse.outputs("detections").at(k));
      roi.run_frame();
      fine.push("image", image);
      fine.push("roi", roi.outputs("roi").at(k));
      fine.run_frame();
    };
    chain(coarse_left, roi_left, fine_left, left);
    chain(coarse_right, roi_right, fine_right, right);
    for (auto* triangulate : {&corrected, &plain}) {
      triangulate->push("left", fine_left.outputs("detections").at(k));
      triangulate->push("right", fine_right.outputs("detections").at(k));
      triangulate->push("left_roi", roi_left.outputs("roi").at(k));
      triangulate->push("right_roi", roi_right.outputs("roi").at(k));
      triangulate->push("geometry", geometry);
      triangulate->run_frame();
    }
    const auto truth = scene.outputs_as<Points3D>("positions.0").at(k);
    ASSERT_EQ(truth->ids.at(0), 0);  // the ball
    const cv::Point3d ball = truth->points.at(0);
    const auto estimate = corrected.outputs_as<Points3D>("points").at(k);
    ASSERT_EQ(estimate->points.size(), 1u) << "frame " << k;
    const cv::Point3d e = estimate->points[0] - ball;
    std::printf("frame %zu: error (%.3f, %.3f, %.3f) mm\n", k, e.x * 1e3, e.y * 1e3, e.z * 1e3);
    EXPECT_LT(std::abs(e.z), 1.1e-3) << "frame " << k << ": Z error " << e.z * 1e3 << " mm";
    EXPECT_LT(std::hypot(e.x, e.y), 0.2e-3) << "frame " << k << ": X/Y error " << e.x * 1e3 << ", " << e.y * 1e3;
    // The uncorrected estimate is closer by r²/Z (0.53..0.57 mm here), within the same noise.
    const cv::Point3d p = plain.outputs_as<Points3D>("points").at(k)->points.at(0);
    EXPECT_NEAR(p.z - estimate->points[0].z, -0.0004 / ball.z, 0.05e-3) << "frame " << k;
  }
  EXPECT_EQ(frames, 3);
}
