// The geometry.* stages through the one-stage harness.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/geometry_types.hpp>

#include "../stage_test_support.hpp"
#include "triangulation.hpp"

namespace vg = visionpipe::geometry;
using visionpipe::Detection;
using visionpipe::Detections;
using visionpipe::Disparity;
using visionpipe::Metrics;
using visionpipe::Points3D;
using visionpipe::Roi;
using visionpipe::StereoGeometry;
using vp_test::error_of;
using vp_test::make_stage;
using vp_test::ScratchDir;

namespace {

constexpr double kFocal = 3478.26, kBaseline = 0.1, kCx = 1223.5, kCy = 1023.5;
const cv::Size kSize(2448, 2048);

StereoGeometry rectified_geometry(double cx2 = kCx) {
  StereoGeometry g;
  g.P1 = cv::Matx34d(kFocal, 0, kCx, 0, 0, kFocal, kCy, 0, 0, 0, 1, 0);
  g.P2 = cv::Matx34d(kFocal, 0, cx2, -kFocal * kBaseline, 0, kFocal, kCy, 0, 0, 0, 1, 0);
  // OpenCV's Q for these P1, P2 (Tx = -B): W = (d - (cx1 - cx2)) / B.
  g.Q = cv::Matx44d(1, 0, 0, -kCx, 0, 1, 0, -kCy, 0, 0, 0, kFocal, 0, 0, 1 / kBaseline, -(kCx - cx2) / kBaseline);
  g.baseline_m = kBaseline;
  g.focal_px = kFocal;
  g.principal_left = {kCx, kCy};
  g.principal_right = {cx2, kCy};
  g.image_size = kSize;
  g.K1 = g.K2 = cv::Matx33d(kFocal, 0, kCx, 0, kFocal, kCy, 0, 0, 1);
  g.T = cv::Vec3d(-kBaseline, 0, 0);
  g.calibration_image_size = kSize;
  return g;
}

Detections one_box(cv::Point2d center, double radius, cv::Size image_size, double score = 50) {
  Detections d;
  d.image_size = image_size;
  Detection item;
  item.box = cv::Rect2d(center.x - radius, center.y - radius, 2 * radius, 2 * radius);
  item.score = score;
  d.items.push_back(item);
  return d;
}

}  // namespace

// ---- geometry.triangulate_disparity ------------------------------------------------------------

TEST(TriangulateDisparity, MedianOfADiscWithOutliersGivesEq14) {
  ScratchDir dir;
  auto h = make_stage("stage: geometry.triangulate_disparity\nparams: {statistic: median}\n", dir.path());
  const cv::Point3d X(0.05, -0.02, 0.7);
  const double d = kFocal * kBaseline / X.z;
  const cv::Point2d c(kCx + kFocal * X.x / X.z, kCy + kFocal * X.y / X.z);
  Disparity disparity;
  disparity.values = cv::Mat(kSize, CV_32F, cv::Scalar(Disparity::kInvalid));
  cv::circle(disparity.values, cv::Point(cvRound(c.x), cvRound(c.y)), 100, cv::Scalar(d), cv::FILLED);
  // A fifth of the disc wrong (a mismatched stripe): the median does not move.
  disparity.values(cv::Rect(cvRound(c.x) - 100, cvRound(c.y) - 10, 200, 30)) = cv::Scalar(d + 40);
  h.push("disparity", disparity);
  h.push("detections", one_box(c, 100, kSize));
  h.push("geometry", rectified_geometry());
  h.run_frame();
  const auto points = h.outputs_as<Points3D>("points");
  ASSERT_EQ(points.size(), 1u);
  ASSERT_EQ(points[0]->points.size(), 1u);
  EXPECT_EQ(points[0]->ids, std::vector<int>{0});
  EXPECT_EQ(points[0]->frame, "left_rectified");
  // Exact up to float rounding of the stored disparity (~3e-5 px at 497 px: ~0.1 um in Z).
  EXPECT_LT(cv::norm(points[0]->points[0] - X), 1e-6);
  // One covariance per point; its depth part is Z^2 s_d / (f B) for the default s_d = 0.25 px.
  ASSERT_EQ(points[0]->covariance.size(), 1u);
  EXPECT_NEAR(std::sqrt(points[0]->covariance[0](2, 2)), X.z * X.z * 0.25 / (kFocal * kBaseline), 1e-9);
  const auto metrics = h.outputs_as<Metrics>("metrics");
  EXPECT_NEAR(metrics[0]->values.at("disparity_px"), d, 1e-4);
  EXPECT_DOUBLE_EQ(metrics[0]->values.at("triangulated_count"), 1.0);
}

// Every point packet names its frame: a geometry without one is refused, not passed on unnamed.
TEST(TriangulateDisparity, AGeometryNamingNoFrameIsRefused) {
  ScratchDir dir;
  auto h = make_stage("stage: geometry.triangulate_disparity\n", dir.path());
  Disparity disparity;
  disparity.values = cv::Mat(kSize, CV_32F, cv::Scalar(100.0));
  StereoGeometry g = rectified_geometry();
  g.frame.clear();
  h.push("disparity", disparity);
  h.push("detections", one_box({kCx, kCy}, 50, kSize));
  h.push("geometry", g);
  EXPECT_NE(error_of([&] { h.run_frame(); })
                .find("the stereo geometry's frame is empty, so the triangulated points would name no coordinate frame"),
            std::string::npos);
}

// A sphere off the axis: the point lies on the ray bisecting the box edges' angles (through the
// sphere's centre), not on the box centre's; a box cut by the image border gives no point.
TEST(TriangulateDisparity, SphereOffTheAxisAndBoxesCutByTheBorder) {
  ScratchDir dir;
  StereoGeometry g = rectified_geometry();
  g.focal_px = 500;  // a wide view (the direct method reads focal, baseline and principal points)
  const double f = g.focal_px, cx = g.principal_left.x, cy = g.principal_left.y;
  // A sphere of radius 0.2 m, centre at 50 deg to the right at 2 m: its image's horizontal edges
  // are the tangent rays at 50 deg +- asin(0.2 / 2).
  const double theta = 50 * M_PI / 180, half = std::asin(0.1), distance = 2.0, radius = 0.2;
  const double left = cx + f * std::tan(theta - half), right = cx + f * std::tan(theta + half);
  const double top = cy - f * std::tan(half), bottom = cy + f * std::tan(half);
  const auto run = [&](const cv::Rect2d& box, double surface_depth) {
    auto h = make_stage("stage: geometry.triangulate_disparity\nparams: {sphere_radius_m: 0.2, region_scale: 0.1}\n",
                        dir.path());
    Disparity disparity;
    const double d = f * g.baseline_m / surface_depth + (g.principal_left.x - g.principal_right.x);
    disparity.values = cv::Mat(g.image_size, CV_32F, cv::Scalar(d));
    h.push("disparity", disparity);
    Detections det;
    det.items.push_back({box, 1.0, 0, ""});
    h.push("detections", det);
    h.push("geometry", g);
    h.run_frame();
    h.close();
    return std::pair{h.outputs_as<Points3D>("points")[0], h.metrics().values.at("truncated_count")};
  };
  // The nearest surface point on the centre ray, at distance - radius: its z-depth.
  const double surface_z = (distance - radius) * std::cos(theta);
  const auto [points, cut] = run({left, top, right - left, bottom - top}, surface_z);
  ASSERT_EQ(points->points.size(), 1u);
  EXPECT_NEAR(points->points[0].x, distance * std::sin(theta), 0.004) << "a small central region: about the nearest point";
  EXPECT_NEAR(points->points[0].z, distance * std::cos(theta), 0.004);
  EXPECT_EQ(cut, 0);
  const auto [none, cut_once] = run({left, top, g.image_size.width - 0.5 - left, bottom - top}, surface_z);
  EXPECT_TRUE(none->points.empty()) << "the box reaches the last column: cut";
  EXPECT_EQ(cut_once, 1);
}

TEST(TriangulateDisparity, MeanIsPulledByOutliersTrimmedMeanLess) {
  ScratchDir dir;
  const auto run = [&](const std::string& params) {
    auto h = make_stage("stage: geometry.triangulate_disparity\nparams: " + params + "\n", dir.path());
    Disparity disparity;
    disparity.values = cv::Mat(cv::Size(200, 100), CV_32F, cv::Scalar(100.0f));
    disparity.values(cv::Rect(0, 0, 10, 100)) = cv::Scalar(200.0f);  // 5 % of the box at 200
    StereoGeometry g = rectified_geometry();
    g.image_size = disparity.values.size();
    h.push("disparity", disparity);
    Detections det;
    det.items.push_back({cv::Rect2d(-0.5, -0.5, 200, 100), 1.0, 0, ""});
    h.push("detections", det);
    h.push("geometry", g);
    h.run_frame();
    return h.outputs_as<Metrics>("metrics")[0]->values.at("disparity_px");
  };
  // The box is the whole image: border_margin_px -1 takes it (by default a box cut by the border
  // gets no point, tested below).
  EXPECT_NEAR(run("{statistic: mean, region: box, region_scale: 1.0, border_margin_px: -1}"), 105.0, 1e-9);
  EXPECT_NEAR(run("{statistic: trimmed_mean, trim_fraction: 0.15, region: box, region_scale: 1.0, border_margin_px: -1}"),
              100.0, 1e-9);
  EXPECT_NEAR(run("{statistic: median, region: box, region_scale: 1.0, border_margin_px: -1}"), 100.0, 1e-9);
}

TEST(TriangulateDisparity, QMethodAgreesWithDirectWhenPrincipalPointsDiffer) {
  ScratchDir dir;
  const double cx2 = kCx - 60;  // no zero-disparity rectification
  const cv::Point3d X(-0.03, 0.01, 0.9);
  const cv::Point2d c(kCx + kFocal * X.x / X.z, kCy + kFocal * X.y / X.z);
  const double d = kFocal * kBaseline / X.z + (kCx - cx2);
  std::vector<cv::Point3d> got;
  for (const char* method : {"direct", "q"}) {
    auto h = make_stage(std::string("stage: geometry.triangulate_disparity\nparams: {method: ") + method + "}\n",
                        dir.path());
    Disparity disparity;
    disparity.values = cv::Mat(kSize, CV_32F, cv::Scalar(d));
    h.push("disparity", disparity);
    h.push("detections", one_box(c, 50, kSize));
    h.push("geometry", rectified_geometry(cx2));
    h.run_frame();
    got.push_back(h.outputs_as<Points3D>("points")[0]->points.at(0));
  }
  EXPECT_LT(cv::norm(got[0] - X), 1e-6);
  EXPECT_LT(cv::norm(got[1] - X), 1e-6);
}

TEST(TriangulateDisparity, TooFewValidPixelsGiveNoPoint) {
  ScratchDir dir;
  auto h = make_stage("stage: geometry.triangulate_disparity\nparams: {min_valid_fraction: 0.5}\n", dir.path());
  Disparity disparity;
  disparity.values = cv::Mat(kSize, CV_32F, cv::Scalar(Disparity::kInvalid));
  disparity.values(cv::Rect(1090, 1000, 20, 200)) = cv::Scalar(400.0f);  // a sliver of the region
  h.push("disparity", disparity);
  h.push("detections", one_box({1100, 1100}, 100, kSize));
  h.push("geometry", rectified_geometry());
  h.run_frame();
  EXPECT_TRUE(h.outputs_as<Points3D>("points")[0]->points.empty());
  const auto& m = h.outputs_as<Metrics>("metrics")[0]->values;
  EXPECT_DOUBLE_EQ(m.at("triangulated_count"), 0.0);
  EXPECT_GT(m.at("valid_fraction"), 0.0);
  EXPECT_LT(m.at("valid_fraction"), 0.5);
  EXPECT_EQ(m.count("disparity_px"), 0u);
}

TEST(TriangulateDisparity, SeveralTargetsBestScoreFirstWithIds) {
  ScratchDir dir;
  auto h = make_stage("stage: geometry.triangulate_disparity\nparams: {max_targets: 2, first_id: 5}\n", dir.path());
  Disparity disparity;
  disparity.values = cv::Mat(kSize, CV_32F, cv::Scalar(400.0f));
  disparity.values(cv::Rect(0, 0, 1224, 2048)) = cv::Scalar(300.0f);
  Detections det = one_box({600, 1000}, 40, kSize, 10);         // weaker, on the 300 px half
  det.items.push_back(one_box({1800, 1000}, 40, kSize, 90).items[0]);  // stronger, on the 400 px half
  det.items.push_back(one_box({1800, 500}, 40, kSize, 1).items[0]);    // third: beyond max_targets
  h.push("disparity", disparity);
  h.push("detections", det);
  h.push("geometry", rectified_geometry());
  h.run_frame();
  const auto p = h.outputs_as<Points3D>("points")[0];
  ASSERT_EQ(p->points.size(), 2u);
  EXPECT_EQ(p->ids, (std::vector<int>{5, 6}));
  EXPECT_NEAR(p->points[0].z, kFocal * kBaseline / 400.0, 1e-9);
  EXPECT_NEAR(p->points[1].z, kFocal * kBaseline / 300.0, 1e-9);
}

TEST(TriangulateDisparity, SphereCorrectionMovesTheSurfaceMedianToTheCentre) {
  // The exact disparity map of a ball (ray-sphere intersections, perspective), its box the
  // bounding box of the pixels that see it, as sim.scene's boxes are.
  const cv::Point3d c(0.05, -0.01, 0.7);
  const double r = 0.02;
  Disparity disparity;
  disparity.values = cv::Mat(kSize, CV_32F, cv::Scalar(Disparity::kInvalid));
  cv::Rect box;
  for (int v = 850; v < 1150; ++v)
    for (int u = 1300; u < 1650; ++u) {
      const cv::Vec3d d((u - kCx) / kFocal, (v - kCy) / kFocal, 1.0), cc(c.x, c.y, c.z);
      const double b = d.dot(cc), a = d.dot(d), disc = b * b - a * (cc.dot(cc) - r * r);
      if (disc < 0) continue;
      const double z = (b - std::sqrt(disc)) / a;  // depth of the nearer intersection (d has z = 1)
      disparity.values.at<float>(v, u) = static_cast<float>(kFocal * kBaseline / z);
      box |= cv::Rect(u, v, 1, 1);
    }
  Detections det;
  det.image_size = kSize;
  det.items.push_back({cv::Rect2d(box.x - 0.5, box.y - 0.5, box.width, box.height), 1.0, 0, ""});
  ScratchDir dir;
  const auto z_error = [&](const std::string& params) {
    auto h = make_stage("stage: geometry.triangulate_disparity\nparams: " + params + "\n", dir.path());
    h.push("disparity", disparity);
    h.push("detections", det);
    h.push("geometry", rectified_geometry());
    h.run_frame();
    const double e = h.outputs_as<Points3D>("points")[0]->points.at(0).z - c.z;
    std::printf("%s: Z error %.3f mm\n", params.c_str(), e * 1e3);
    return e;
  };
  // Uncorrected: the median surface, r·sqrt(1 - 0.8²/2) = 0.825·r = 16.5 mm in front.
  EXPECT_NEAR(z_error("{}"), -r * std::sqrt(1 - 0.32), 0.5e-3);
  // Corrected, median and mean: what is left is the orthographic approximation (sub-millimetre).
  EXPECT_NEAR(z_error("{sphere_radius_m: 0.02}"), 0.0, 0.5e-3);
  EXPECT_NEAR(z_error("{sphere_radius_m: 0.02, statistic: mean}"), 0.0, 0.5e-3);
  EXPECT_NEAR(z_error("{sphere_radius_m: 0.02, region_scale: 0.5}"), 0.0, 0.5e-3);
  const std::string message = error_of([&] {
    make_stage("stage: geometry.triangulate_disparity\nparams: {sphere_radius_m: 0.02, region: box}\n", dir.path());
  });
  EXPECT_NE(message.find("region: ellipse"), std::string::npos) << message;
}

TEST(TriangulateDisparity, SizeMismatchAndBadParamsAreClearErrors) {
  ScratchDir dir;
  auto h = make_stage("stage: geometry.triangulate_disparity\n", dir.path());
  Disparity disparity;
  disparity.values = cv::Mat(cv::Size(640, 480), CV_32F, cv::Scalar(10.0f));
  h.push("disparity", disparity);
  h.push("detections", one_box({100, 100}, 10, cv::Size(640, 480)));
  h.push("geometry", rectified_geometry());
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("640x480"), std::string::npos) << message;
  EXPECT_NE(message.find("2448x2048"), std::string::npos) << message;

  const std::string params = error_of([&] {
    make_stage("stage: geometry.triangulate_disparity\nparams: {statistic: mode, region_scale: 0, trim_fraction: 0.7, "
               "disparity_sigma_px: -1, center_sigma_px: 2000}\n",
               dir.path());
  });
  for (const char* key : {"statistic", "region_scale", "trim_fraction", "disparity_sigma_px", "center_sigma_px"})
    EXPECT_NE(params.find(key), std::string::npos) << key << " in: " << params;
}

// ---- geometry.triangulate_pixel_offset ---------------------------------------------------------

namespace {

struct OffsetCase {
  StereoGeometry g = rectified_geometry();
  cv::Point3d X{0.1, 0.0, 0.7};
  cv::Point2d left() const { return vg::project(g.P1, X); }
  cv::Point2d right() const { return vg::project(g.P2, X); }
};

}  // namespace

TEST(TriangulatePixelOffset, RoiLocalCentresPlusOffsetsGiveTheExactPoint) {
  ScratchDir dir;
  auto h = make_stage("stage: geometry.triangulate_pixel_offset\n", dir.path());
  OffsetCase c;
  const Roi left_roi{cv::Rect(1600, 900, 300, 250), "left"}, right_roi{cv::Rect(1100, 880, 320, 260), "right"};
  // What the detector saw inside each ROI: the full-image centre minus the ROI's corner (Δu, Δv).
  h.push("left", one_box(c.left() - cv::Point2d(left_roi.rect.tl()), 100, left_roi.rect.size()));
  h.push("right", one_box(c.right() - cv::Point2d(right_roi.rect.tl()), 100, right_roi.rect.size()));
  h.push("left_roi", left_roi);
  h.push("right_roi", right_roi);
  h.push("geometry", c.g);
  h.run_frame();
  const auto p = h.outputs_as<Points3D>("points")[0];
  ASSERT_EQ(p->points.size(), 1u);
  EXPECT_LT(cv::norm(p->points[0] - c.X), 1e-9);
  const auto& m = h.outputs_as<Metrics>("metrics")[0]->values;
  EXPECT_NEAR(m.at("disparity_px"), kFocal * kBaseline / 0.7, 1e-6);
  EXPECT_LT(m.at("residual_px"), 1e-6);
}

TEST(TriangulatePixelOffset, FullImageDetectionsWithoutRois) {
  ScratchDir dir;
  auto h = make_stage("stage: geometry.triangulate_pixel_offset\n", dir.path());
  OffsetCase c;
  h.push("left", one_box(c.left(), 100, kSize));
  h.push("right", one_box(c.right(), 100, kSize));
  h.push("geometry", c.g);
  h.run_frame();
  EXPECT_LT(cv::norm(h.outputs_as<Points3D>("points")[0]->points.at(0) - c.X), 1e-9);
}

TEST(TriangulatePixelOffset, OriginalProjectionUsesKRT) {
  ScratchDir dir;
  auto h = make_stage("stage: geometry.triangulate_pixel_offset\nparams: {projection: original}\n", dir.path());
  OffsetCase c;
  c.g.left_camera = "cam_l";
  h.push("left", one_box(c.left(), 100, kSize));
  h.push("right", one_box(c.right(), 100, kSize));
  h.push("geometry", c.g);
  h.run_frame();
  const auto p = h.outputs_as<Points3D>("points")[0];
  EXPECT_EQ(p->frame, "cam_l");
  EXPECT_LT(cv::norm(p->points.at(0) - c.X), 1e-9);
}

TEST(TriangulatePixelOffset, RowMismatchEmptyRoiAndMissingDetectionGiveNoPoint) {
  ScratchDir dir;
  auto h = make_stage("stage: geometry.triangulate_pixel_offset\nparams: {max_row_difference_px: 2}\n", dir.path());
  OffsetCase c;
  // Frame 0: the right centre 10 rows off: two different things, not triangulated.
  h.push("left", one_box(c.left(), 100, kSize));
  h.push("right", one_box(c.right() + cv::Point2d(0, 10), 100, kSize));
  h.push("geometry", c.g);
  h.run_frame();
  // Frame 1: an empty left ROI (no target found upstream).
  h.push("left", Detections{});
  h.push("right", one_box(c.right(), 100, kSize));
  h.push("left_roi", Roi{cv::Rect(), "left"});
  h.push("geometry", c.g);
  h.run_frame();
  // Frame 2: no right detection.
  h.push("left", one_box(c.left(), 100, kSize));
  h.push("right", Detections{{}, "right", kSize});
  h.push("geometry", c.g);
  h.run_frame();
  for (const auto& p : h.outputs_as<Points3D>("points")) EXPECT_TRUE(p->points.empty());
  const auto m = h.outputs_as<Metrics>("metrics");
  EXPECT_NEAR(m[0]->values.at("row_difference_px"), -10.0, 1e-9);
  for (const auto& frame : m) EXPECT_DOUBLE_EQ(frame->values.at("triangulated"), 0.0);
  h.close();
  EXPECT_DOUBLE_EQ(h.metrics().values.at("rejected_row_difference_count"), 1.0);
}

TEST(TriangulatePixelOffset, FullImageDetectionWithAnRoiIsRefused) {
  ScratchDir dir;
  auto h = make_stage("stage: geometry.triangulate_pixel_offset\n", dir.path());
  OffsetCase c;
  h.push("left", one_box(c.left(), 100, kSize));  // full-image coordinates...
  h.push("right", one_box(c.right(), 100, kSize));
  h.push("left_roi", Roi{cv::Rect(1600, 900, 300, 250), "left"});  // ...but an ROI connected
  h.push("geometry", c.g);
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("ROI-local"), std::string::npos) << message;
  EXPECT_NE(message.find("300x250"), std::string::npos) << message;
}

TEST(TriangulatePixelOffset, GeometryWithoutFocalIsAnError) {
  ScratchDir dir;
  auto h = make_stage("stage: geometry.triangulate_pixel_offset\n", dir.path());
  h.push("left", one_box({100, 100}, 10, kSize));
  h.push("right", one_box({90, 100}, 10, kSize));
  h.push("geometry", StereoGeometry{});
  EXPECT_NE(error_of([&] { h.run_frame(); }).find("stereo.rectify"), std::string::npos);
  EXPECT_NE(error_of([&] {
              make_stage("stage: geometry.triangulate_pixel_offset\nparams: {projection: affine}\n", dir.path());
            }).find("projection"),
            std::string::npos);
}

// ---- geometry.triangulate_general --------------------------------------------------------------

TEST(TriangulateGeneral, RotatedPairWithDistortion) {
  ScratchDir dir;
  auto h = make_stage("stage: geometry.triangulate_general\n", dir.path());
  StereoGeometry g;
  g.K1 = cv::Matx33d(3400, 0, 1200, 0, 3440, 1010, 0, 0, 1);
  g.K2 = cv::Matx33d(3510, 0, 1250, 0, 3480, 1030, 0, 0, 1);
  g.D1 = {-0.05, 0.02, 0, 0, 0};
  g.D2 = {-0.04, 0.01, 0, 0, 0};
  cv::Rodrigues(cv::Vec3d(0.01, -0.06, 0.0), g.R);
  g.T = cv::Vec3d(-0.1, 0.002, 0.004);
  g.left_camera = "left";
  const cv::Point3d X(0.04, -0.02, 0.75);
  std::vector<cv::Point2d> l, r;
  cv::Vec3d rvec;
  cv::Rodrigues(g.R, rvec);
  cv::projectPoints(std::vector<cv::Point3d>{X}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), g.K1, g.D1, l);
  cv::projectPoints(std::vector<cv::Point3d>{X}, rvec, g.T, g.K2, g.D2, r);
  h.push("left", one_box(l[0], 80, kSize));
  h.push("right", one_box(r[0], 80, kSize));
  h.push("geometry", g);
  h.run_frame();
  const auto p = h.outputs_as<Points3D>("points")[0];
  EXPECT_EQ(p->frame, "left");
  EXPECT_LT(cv::norm(p->points.at(0) - X), 1e-5);
}

TEST(TriangulateGeneral, MissingCalibrationIsAnError) {
  ScratchDir dir;
  auto h = make_stage("stage: geometry.triangulate_general\n", dir.path());
  StereoGeometry g;
  g.K1 = g.K2 = cv::Matx33d::zeros();
  h.push("left", one_box({100, 100}, 10, kSize));
  h.push("right", one_box({90, 100}, 10, kSize));
  h.push("geometry", g);
  EXPECT_NE(error_of([&] { h.run_frame(); }).find("no usable calibration"), std::string::npos);
}
