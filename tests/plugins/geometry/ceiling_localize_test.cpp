// geometry.ceiling_localize through the one-stage harness: the paper's straight-down formula
// (X = x (H_C - H_R) / f); a tilted camera's pixels land where cv::projectPoints put them; raw
// (distorted) pixels with pixels: distorted; marks at the border, of another label, of another
// camera; bad parameters and frames.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/calib3d.hpp>

#include <visionpipe/frames.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Detection;
using visionpipe::Detections;
using visionpipe::Points3D;

std::string rig(const std::string& distortion = "") {
  return "rig:\n  cameras:\n    - name: ceiling\n      intrinsics: {fx: 320, fy: 330, cx: 319.5, cy: 239.5, width: 640, "
         "height: 480}\n" +
         (distortion.empty() ? std::string() : "      distortion: " + distortion + "\n");
}

// Straight down from (2.5, 2.0, 2.75), image top = room +x (optical x = -y, y = -x, z = -z).
const std::string kDown = "frames:\n  - {child: ceiling, parent: world, translation: [2.5, 2.0, 2.75], rpy_deg: [180, 0, -90]}\n";

Detections marks(std::vector<cv::Point2d> centres, int label = 2, const std::string& camera = "ceiling") {
  Detections d;
  d.camera = camera;
  d.image_size = {640, 480};
  for (const auto& c : centres) {
    Detection m;
    m.box = cv::Rect2d(c.x - 5, c.y - 5, 10, 10);
    m.label = label;
    m.score = 1;
    d.items.push_back(m);
  }
  return d;
}

struct Located {
  Points3D points;
  visionpipe::Metrics metrics;
};

Located locate(const ScratchDir& dir, const std::string& params, const Detections& in, const std::string& frames = kDown) {
  // The defaults of these tests, unless `params` sets the key.
  std::string all = params;
  for (const char* key_value : {"calibration: rig.yaml", "camera: ceiling", "camera_frame: ceiling", "target_frame: world"}) {
    const std::string kv = key_value;
    if (params.find(kv.substr(0, kv.find(':') + 1)) == std::string::npos) all += ", " + kv;
  }
  auto h = make_stage("stage: geometry.ceiling_localize\nparams: {" + all + "}\n" + frames, dir.path());
  h.push("detections", in);
  h.run_frame();
  const auto out = h.outputs_as<Points3D>("points");
  EXPECT_EQ(out.size(), 1u);
  Located l{out.empty() ? Points3D{} : *out[0], {}};
  h.close();
  l.metrics = h.metrics();
  return l;
}

}  // namespace

TEST(CeilingLocalize, StraightDownIsThePapersFormula) {
  ScratchDir dir;
  write_text(dir / "rig.yaml", rig());
  // A mark 1.273 m high: the camera is H_C - H_R = 1.477 m above it. Pixel offsets (du, dv) from
  // the principal point scale by 1.477 / f: image right (+u) is room -y, image down (+v) is room -x.
  const double above = 2.75 - 1.273;
  const auto l = locate(dir, "mark_height_m: 1.273, max_marks: 3, id: 7",
                        marks({{319.5, 239.5}, {419.5, 239.5}, {319.5, 39.5}}));
  ASSERT_EQ(l.points.points.size(), 3u);
  EXPECT_EQ(l.points.frame, "world");
  EXPECT_EQ(l.points.ids, (std::vector<int>{7, 8, 9}));
  const cv::Point3d expected[] = {{2.5, 2.0, 1.273}, {2.5, 2.0 - 100 * above / 320, 1.273}, {2.5 + 200 * above / 330, 2.0, 1.273}};
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    EXPECT_NEAR(l.points.points[k].x, expected[k].x, 1e-9);
    EXPECT_NEAR(l.points.points[k].y, expected[k].y, 1e-9);
    EXPECT_NEAR(l.points.points[k].z, expected[k].z, 1e-9);
  }
  EXPECT_EQ(l.metrics.values.at("located_count"), 3);
}

TEST(CeilingLocalize, ATiltedCameraPutsProjectedPointsBack) {
  ScratchDir dir;
  write_text(dir / "rig.yaml", rig("{k1: -0.2, k2: 0.05, p1: 0.001, p2: 0.002, k3: 0}"));
  // A camera on a wall at 2.4 m, tilted: roll 180 + 35 deg, yaw -90 + 20 deg.
  const std::string frames = "frames:\n  - {child: ceiling, parent: world, translation: [0.3, 1.0, 2.4], rpy_deg: [-145, 5, -70]}\n";
  const cv::Matx33d R = visionpipe::rotation_from_rpy(-145 * CV_PI / 180, 5 * CV_PI / 180, -70 * CV_PI / 180);
  const cv::Vec3d t(0.3, 1.0, 2.4);
  const std::vector<cv::Point3d> truth = {{1.2, 1.5, 0.8}, {2.0, 0.4, 0.8}, {1.6, 2.1, 0.8}};
  // World -> camera: p_c = R^T (p_w - t).
  std::vector<cv::Point3d> in_camera;
  for (const auto& p : truth) {
    const cv::Vec3d c = R.t() * (cv::Vec3d(p.x, p.y, p.z) - t);
    in_camera.emplace_back(c[0], c[1], c[2]);
  }
  const cv::Matx33d K(320, 0, 319.5, 0, 330, 239.5, 0, 0, 1);
  const cv::Vec<double, 5> D(-0.2, 0.05, 0.001, 0.002, 0);
  std::vector<cv::Point2d> raw;
  cv::projectPoints(in_camera, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, raw);
  for (const auto& p : raw) ASSERT_TRUE(p.x > 20 && p.x < 620 && p.y > 20 && p.y < 460) << p;
  const auto l = locate(dir, "mark_height_m: 0.8, max_marks: 3, pixels: distorted", marks(raw), frames);
  ASSERT_EQ(l.points.points.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    EXPECT_NEAR(l.points.points[k].x, truth[k].x, 1e-5);
    EXPECT_NEAR(l.points.points[k].y, truth[k].y, 1e-5);
  }
  // The same raw pixels taken as undistorted miss by centimetres: the distortion matters.
  const auto wrong = locate(dir, "mark_height_m: 0.8, max_marks: 3", marks(raw), frames);
  double worst = 0;
  for (int k = 0; k < 3; ++k) worst = std::max(worst, cv::norm(wrong.points.points[k] - truth[k]));
  EXPECT_GT(worst, 0.02);
}

TEST(CeilingLocalize, BorderMarksOtherLabelsAndRaysAwayFromThePlaneAreDropped) {
  ScratchDir dir;
  write_text(dir / "rig.yaml", rig());
  // One at the border (box x from -2), one of another label, one good one.
  Detections d = marks({{3, 200}, {300, 200}, {320, 240}});
  d.items[1].label = 5;
  const auto l = locate(dir, "mark_height_m: 1.0, max_marks: 5, label: 2", d);
  ASSERT_EQ(l.points.points.size(), 1u);
  EXPECT_EQ(l.metrics.values.at("cut_by_border_count"), 1);
  // A plane above the camera is behind it: nothing, counted, and the packet is still sent.
  const auto above = locate(dir, "mark_height_m: 3.0", marks({{320, 240}}));
  EXPECT_TRUE(above.points.points.empty());
  EXPECT_EQ(above.metrics.values.at("rays_missing_plane_count"), 1);
  EXPECT_EQ(above.metrics.values.at("frames_without_mark_count"), 0);
  const auto none = locate(dir, "mark_height_m: 1.0", marks({}));
  EXPECT_TRUE(none.points.points.empty());
  EXPECT_EQ(none.metrics.values.at("frames_without_mark_count"), 1);
}

TEST(CeilingLocalize, ErrorsNameTheKeyTheFrameOrTheCamera) {
  ScratchDir dir;
  write_text(dir / "rig.yaml", rig());
  std::string m = error_of([&] { locate(dir, "mark_height_m: 1.0", marks({{320, 240}}, 2, "head_left")); });
  EXPECT_NE(m.find("frame 0"), std::string::npos) << m;
  EXPECT_NE(m.find("camera 'head_left'"), std::string::npos) << m;
  Detections small = marks({{100, 100}});
  small.image_size = {320, 240};
  m = error_of([&] { locate(dir, "mark_height_m: 1.0", small); });
  EXPECT_NE(m.find("320x240"), std::string::npos) << m;
  m = error_of([&] { locate(dir, "mark_height_m: 1.0, target_frame: room", marks({})); });
  EXPECT_NE(m.find("room"), std::string::npos) << m;
  m = error_of([&] { locate(dir, "mark_height_m: 1.0, pixels: fisheye", marks({})); });
  EXPECT_NE(m.find("pixels"), std::string::npos) << m;
  m = error_of([&] { locate(dir, "mark_height_m: 1.0, max_marks: 0", marks({})); });
  EXPECT_NE(m.find("max_marks"), std::string::npos) << m;
  m = error_of([&] { locate(dir, "mark_height_m: 1.0, camera: floor", marks({})); });
  EXPECT_NE(m.find("its cameras: ceiling"), std::string::npos) << m;
}
