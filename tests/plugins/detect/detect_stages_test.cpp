// detect.hough_circle and detect.roi through the one-stage harness, and the circle refinement.
//
// Why 0.5 px for the plain Hough centre: HOUGH_GRADIENT accumulates centre votes in cells dp px
// wide (dp = 1 here) and reports the winning cell, so even on a perfect edge its centre is off by
// up to half a cell per axis. The edge-fit refinement (circle_fit.hpp) has no grid: on an exact,
// antialiased edge it is limited by the sampling of the edge profile (a few hundredths of a pixel),
// which the tests bound at 0.05 px, and at 0.1 px with noise of 5 grey levels.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include <visionpipe/geometry_types.hpp>

#include "../stage_test_support.hpp"
#include "circle_fit.hpp"
#include "drawn_circle.hpp"

using visionpipe::Detection;
using visionpipe::Detections;
using visionpipe::Image;
using visionpipe::Roi;
using vp_test::error_of;
using vp_test::make_stage;
using vp_test::ScratchDir;

namespace {

cv::Point2d center_of(const Detection& d) { return {d.box.x + d.box.width / 2, d.box.y + d.box.height / 2}; }

const char* kHough = R"(stage: detect.hough_circle
params: {min_radius_px: 30, max_radius_px: 60, accumulator_threshold: 20, min_dist_px: 50, refine: %s}
)";

std::string hough_yaml(const char* refine) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, kHough, refine);
  return buffer;
}

struct CenterCase {
  double x, y;
};

}  // namespace

class HoughCentre : public ::testing::TestWithParam<CenterCase> {};

TEST_P(HoughCentre, PlainHoughWithinHalfAPixelRefinedWithinFiveHundredths) {
  ScratchDir dir;
  const cv::Point2d truth(GetParam().x, GetParam().y);
  const cv::Mat image = vp_test::drawn_disc({320, 240}, truth, 45.3, 220, 40);
  for (const char* refine : {"none", "edge_fit"}) {
    auto h = make_stage(hough_yaml(refine), dir.path());
    h.push("image", Image{image, "left"});
    h.run_frame();
    const auto d = h.outputs_as<Detections>("detections")[0];
    ASSERT_FALSE(d->items.empty()) << refine;
    const cv::Point2d c = center_of(d->items[0]);
    const double bound = std::string(refine) == "none" ? 0.5 : 0.05;
    EXPECT_LE(std::abs(c.x - truth.x), bound) << refine << " x " << c.x << " vs " << truth.x;
    EXPECT_LE(std::abs(c.y - truth.y), bound) << refine << " y " << c.y << " vs " << truth.y;
    if (std::string(refine) == "edge_fit") {
      EXPECT_NEAR(d->items[0].box.width / 2, 45.3, 0.05);
    }
    EXPECT_EQ(d->camera, "left");
    EXPECT_EQ(d->image_size, cv::Size(320, 240));
    EXPECT_GT(d->items[0].score, 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(SubPixelCentres, HoughCentre,
                         ::testing::Values(CenterCase{160.0, 120.0}, CenterCase{160.25, 119.5},
                                           CenterCase{150.5, 110.75}, CenterCase{171.37, 127.81},
                                           CenterCase{140.9, 101.1}));

TEST(CircleFit, NoisyEdgeStaysWithinATenth) {
  const cv::Point2d truth(161.3, 118.6);
  const cv::Mat image = vp_test::drawn_disc({320, 240}, truth, 50.0, 200, 60, 5.0);
  const auto r = visionpipe::detect::refine_circle(image, {{161, 119}, 49}, {});
  ASSERT_TRUE(r.has_value());
  EXPECT_LT(cv::norm(r->circle.center - truth), 0.1);
  EXPECT_NEAR(r->circle.radius, 50.0, 0.1);
  EXPECT_GT(r->inliers, 150);
}

TEST(CircleFit, OccludedArcAndClutterEdgeAreRejected) {
  // A third of the disc hidden behind a bright bar (an occluder with its own straight edge).
  const cv::Point2d truth(160.4, 120.2);
  cv::Mat image = vp_test::drawn_disc({320, 240}, truth, 50.0, 200, 60);
  image(cv::Rect(185, 0, 135, 240)) = cv::Scalar(250);
  const auto r = visionpipe::detect::refine_circle(image, {{160, 120}, 50}, {});
  ASSERT_TRUE(r.has_value());
  EXPECT_LT(cv::norm(r->circle.center - truth), 0.1);
  EXPECT_LT(r->inliers, 150);  // the rays that hit the bar's edge were dropped
}

TEST(CircleFit, ExactPointsAndTooFewPoints) {
  std::vector<cv::Point2d> points;
  for (int k = 0; k < 10; ++k)
    points.push_back(cv::Point2d(3, -2) + 7.5 * cv::Point2d(std::cos(0.3 * k), std::sin(0.3 * k)));  // an arc
  const auto c = visionpipe::detect::fit_circle(points);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->center.x, 3, 1e-9);
  EXPECT_NEAR(c->center.y, -2, 1e-9);
  EXPECT_NEAR(c->radius, 7.5, 1e-9);
  EXPECT_FALSE(visionpipe::detect::fit_circle({{0, 0}, {1, 1}}).has_value());
}

TEST(HoughCircle, InsideAnRoiInImageAndRoiCoordinates) {
  ScratchDir dir;
  const cv::Point2d truth(250.3, 140.7);
  cv::Mat image = vp_test::drawn_disc({400, 300}, truth, 40.0, 220, 40);
  // A second, stronger circle outside the ROI that a whole-image search would find too.
  cv::Mat other = vp_test::drawn_disc({400, 300}, {80, 80}, 50.0, 255, 40);
  cv::Mat combined = image.clone();
  other(cv::Rect(0, 0, 150, 150)).copyTo(combined(cv::Rect(0, 0, 150, 150)));
  const Roi roi{cv::Rect(180, 70, 150, 150), "left"};
  for (const char* coordinates : {"image", "roi"}) {
    auto h = make_stage(std::string("stage: detect.hough_circle\nparams: {min_radius_px: 30, max_radius_px: 60, "
                                    "accumulator_threshold: 20, coordinates: ") + coordinates + "}\n",
                        dir.path());
    h.push("image", Image{combined, "left"});
    h.push("roi", roi);
    h.run_frame();
    const auto d = h.outputs_as<Detections>("detections")[0];
    ASSERT_EQ(d->items.size(), 1u) << coordinates;
    const cv::Point2d offset = std::string(coordinates) == "roi" ? cv::Point2d(roi.rect.tl()) : cv::Point2d(0, 0);
    EXPECT_LT(cv::norm(center_of(d->items[0]) + offset - truth), 0.05) << coordinates;
    EXPECT_EQ(d->image_size, std::string(coordinates) == "roi" ? roi.rect.size() : combined.size());
  }
}

TEST(HoughCircle, DownscaledCoarseSearchFindsTheCircleAtFullResolution) {
  ScratchDir dir;
  const cv::Point2d truth(600.4, 410.8);
  const cv::Mat image = vp_test::drawn_disc({1200, 800}, truth, 100.0, 210, 50);
  auto h = make_stage("stage: detect.hough_circle\nparams: {downscale: 4, min_radius_px: 80, max_radius_px: 120, "
                      "accumulator_threshold: 15, refine: none}\n",
                      dir.path());
  h.push("image", Image{image, "left"});
  h.run_frame();
  const auto d = h.outputs_as<Detections>("detections")[0];
  ASSERT_FALSE(d->items.empty());
  // One small-image cell is 4 px: the coarse centre is within 2 px (half a cell) plus the radius
  // rounding of the shrunk image.
  EXPECT_LT(cv::norm(center_of(d->items[0]) - truth), 3.0);
  EXPECT_NEAR(d->items[0].box.width / 2, 100.0, 4.0);
}

TEST(HoughCircle, EmptyRoiNoCircleAndColourInput) {
  ScratchDir dir;
  auto h = make_stage(hough_yaml("edge_fit"), dir.path());
  cv::Mat bgr;
  cv::cvtColor(vp_test::drawn_disc({320, 240}, {160, 120}, 45, 220, 40), bgr, cv::COLOR_GRAY2BGR);
  h.push("image", Image{bgr, "left"});
  h.push("roi", Roi{cv::Rect(), "left"});
  h.run_frame();
  EXPECT_TRUE(h.outputs_as<Detections>("detections")[0]->items.empty());
  h.push("image", Image{cv::Mat(240, 320, CV_8UC3, cv::Scalar(90, 90, 90)), "left"});
  h.run_frame();
  EXPECT_TRUE(h.outputs_as<Detections>("detections")[1]->items.empty());
  h.push("image", Image{bgr, "left"});
  h.run_frame();
  EXPECT_EQ(h.outputs_as<Detections>("detections")[2]->items.size(), 1u);
  h.close();
  EXPECT_DOUBLE_EQ(h.metrics().values.at("frames_with_circle_count"), 1.0);
}

TEST(HoughCircle, BadInputsAndParams) {
  ScratchDir dir;
  auto h = make_stage(hough_yaml("none"), dir.path());
  h.push("image", Image{cv::Mat(10, 10, CV_32F, cv::Scalar(0)), "left"});
  EXPECT_NE(error_of([&] { h.run_frame(); }).find("8-bit"), std::string::npos);
  auto wrong_camera = make_stage(hough_yaml("none"), dir.path());
  wrong_camera.push("image", Image{cv::Mat(10, 10, CV_8U, cv::Scalar(0)), "left"});
  wrong_camera.push("roi", Roi{cv::Rect(0, 0, 5, 5), "right"});
  EXPECT_NE(error_of([&] { wrong_camera.run_frame(); }).find("'right'"), std::string::npos);

  const std::string radii = error_of([&] {
    make_stage("stage: detect.hough_circle\nparams: {min_radius_px: 50, max_radius_px: 20}\n", dir.path());
  });
  EXPECT_NE(radii.find("max_radius_px"), std::string::npos) << radii;
  const std::string alt = error_of([&] {
    make_stage("stage: detect.hough_circle\nparams: {method: gradient_alt, accumulator_threshold: 30}\n", dir.path());
  });
  EXPECT_NE(alt.find("perfectness"), std::string::npos) << alt;
  const std::string kernel = error_of([&] {
    make_stage("stage: detect.hough_circle\nparams: {blur_kernel_px: 4, dp: 0.5, method: circle}\n", dir.path());
  });
  for (const char* key : {"blur_kernel_px", "dp", "method"}) EXPECT_NE(kernel.find(key), std::string::npos) << kernel;
}

TEST(HoughCircle, SaturationChannelSeesAColouredTargetThatGreyCannot) {
  // An orange disc on a grey background of the same grey level (0.299 R + 0.587 G + 0.114 B):
  // invisible in grey, obvious in the HSV saturation.
  ScratchDir dir;
  const cv::Point2d truth(161.2, 118.7);
  const cv::Mat mask = vp_test::drawn_disc({320, 240}, truth, 45, 255, 0);
  const cv::Vec3d orange(30, 130, 250), grey(154, 154, 154);  // BGR, both grey level ~154
  cv::Mat bgr(mask.size(), CV_8UC3);
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      const double a = mask.at<unsigned char>(y, x) / 255.0;
      const cv::Vec3d v = a * orange + (1 - a) * grey;
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(v[0]), cv::saturate_cast<uchar>(v[1]),
                                          cv::saturate_cast<uchar>(v[2]));
    }
  const auto found = [&](const char* channel) {
    auto h = make_stage(std::string("stage: detect.hough_circle\nparams: {min_radius_px: 30, max_radius_px: 60, "
                                    "accumulator_threshold: 20, channel: ") + channel + "}\n",
                        dir.path());
    h.push("image", Image{bgr, "left"});
    h.run_frame();
    // A copy: the packet itself must not outlive the harness that loaded the plugin.
    return Detections(*h.outputs_as<Detections>("detections")[0]);
  };
  EXPECT_TRUE(found("gray").items.empty());
  const Detections saturation = found("saturation");
  ASSERT_EQ(saturation.items.size(), 1u);
  // Saturation is not linear in the antialiased blend of the two colours, and the blend is rounded
  // to 8 bits per channel first: a little less exact than a grey edge.
  EXPECT_LT(cv::norm(center_of(saturation.items[0]) - truth), 0.1);
  // A colour channel of a grey image is a configuration mistake, named as such.
  auto grey_image = make_stage("stage: detect.hough_circle\nparams: {channel: red}\n", dir.path());
  grey_image.push("image", Image{mask, "left"});
  EXPECT_NE(error_of([&] { grey_image.run_frame(); }).find("colour"), std::string::npos);
}

TEST(HoughCircle, GradientAltFindsTheCircle) {
  ScratchDir dir;
  const cv::Point2d truth(160.6, 121.2);
  auto h = make_stage("stage: detect.hough_circle\nparams: {method: gradient_alt, accumulator_threshold: 0.8, "
                      "canny_threshold: 200, min_radius_px: 30, max_radius_px: 60}\n",
                      dir.path());
  h.push("image", Image{vp_test::drawn_disc({320, 240}, truth, 45, 220, 40), "left"});
  h.run_frame();
  const auto d = h.outputs_as<Detections>("detections")[0];
  ASSERT_FALSE(d->items.empty());
  EXPECT_LT(cv::norm(center_of(d->items[0]) - truth), 0.05);
}

// ---- detect.roi ----------------------------------------------------------------------------------

namespace {

Detections boxes(std::vector<std::pair<cv::Rect2d, double>> list, cv::Size size) {
  Detections d;
  d.image_size = size;
  d.camera = "left";
  for (auto& [box, score] : list) d.items.push_back({box, score, 0, ""});
  return d;
}

Roi run_roi(const std::string& params, const Detections* detections, cv::Size size = {640, 480}) {
  ScratchDir dir;
  auto h = make_stage("stage: detect.roi\nparams: " + params + "\n", dir.path());
  h.push("image", Image{cv::Mat(size, CV_8UC1, cv::Scalar(0)), "left"});
  if (detections) h.push("detections", *detections);
  h.run_frame();
  return *h.outputs_as<Roi>("roi")[0];
}

}  // namespace

TEST(RoiStage, FixedRectangleClippedToTheImage) {
  EXPECT_EQ(run_roi("{mode: fixed, rect: [100, 50, 200, 100]}", nullptr).rect, cv::Rect(100, 50, 200, 100));
  EXPECT_EQ(run_roi("{mode: fixed, rect: [500, 400, 300, 300]}", nullptr).rect, cv::Rect(500, 400, 140, 80));
  EXPECT_TRUE(run_roi("{mode: fixed, rect: [700, 0, 10, 10]}", nullptr).rect.empty());
  EXPECT_EQ(run_roi("{mode: fixed, rect: [0, 0, 10, 10]}", nullptr).camera, "left");
}

TEST(RoiStage, AroundTheBestDetectionWithMargins) {
  // Box of pixels 100..139 x 200..219 (Rect2d from the pixel edges), weaker box elsewhere.
  const Detections d = boxes({{cv::Rect2d(10, 10, 5, 5), 1.0}, {cv::Rect2d(99.5, 199.5, 40, 20), 9.0}}, {640, 480});
  EXPECT_EQ(run_roi("{margin: 0}", &d).rect, cv::Rect(100, 200, 40, 20));
  EXPECT_EQ(run_roi("{margin: 10}", &d).rect, cv::Rect(90, 190, 60, 40));
  EXPECT_EQ(run_roi("{margin: 50, margin_unit: pct}", &d).rect, cv::Rect(80, 190, 80, 40));
  // The paper's fixed 600 x 400 window, centred on the box, then clipped.
  EXPECT_EQ(run_roi("{margin: 0, size_px: [60, 40]}", &d).rect, cv::Rect(90, 190, 60, 40));
  EXPECT_EQ(run_roi("{margin: 0, size_px: [600, 400]}", &d).rect, cv::Rect(0, 10, 420, 400));
}

TEST(RoiStage, NoDetectionGivesAnEmptyRoiMissingInputIsAnError) {
  const Detections none = boxes({}, {640, 480});
  EXPECT_TRUE(run_roi("{margin: 10}", &none).rect.empty());
  EXPECT_NE(error_of([&] { run_roi("{margin: 10}", nullptr); }).find("connect it"), std::string::npos);
  const Detections local = boxes({{cv::Rect2d(1, 1, 5, 5), 1.0}}, {100, 100});
  EXPECT_NE(error_of([&] { run_roi("{margin: 10}", &local); }).find("full-image"), std::string::npos);
}

TEST(RoiStage, BadParams) {
  ScratchDir dir;
  const auto problems = [&](const std::string& params) {
    return error_of([&] { make_stage("stage: detect.roi\nparams: " + params + "\n", dir.path()); });
  };
  EXPECT_NE(problems("{mode: fixed, rect: [0, 0, 0, 10]}").find("positive width"), std::string::npos);
  EXPECT_NE(problems("{mode: fixed, rect: [0, 0, 10]}").find("exactly 4"), std::string::npos);
  EXPECT_NE(problems("{size_px: [600, 400]}").find("either size_px or margin"), std::string::npos);
  EXPECT_NE(problems("{size_px: [600, 0], margin: 0}").find("both width and height"), std::string::npos);
  EXPECT_NE(problems("{margin: -1}").find("margin"), std::string::npos);
}
