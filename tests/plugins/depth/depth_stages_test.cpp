// The depth stages through the one-stage harness: depth.sensor_model's noise, holes and underwater
// bias on images of known depth; depth.fit_linear recovering a known a, b and writing the file
// depth.correct_linear reads; depth.at_detections registering a depth camera beside a colour one
// (known R, T) and its robust statistic; every refusal (bad parameters, bad images, bad files).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "../stage_test_support.hpp"

using ::testing::HasSubstr;
using visionpipe::Detection;
using visionpipe::Detections;
using visionpipe::Image;
using visionpipe::Points3D;
using vp_test::error_of;
using vp_test::make_stage;
using vp_test::ScratchDir;

namespace {

Image depth_image(cv::Mat mat, const std::string& camera = "depth1") { return Image{std::move(mat), camera}; }

cv::Mat constant(float z, int w = 64, int h = 48) { return cv::Mat(h, w, CV_32FC1, cv::Scalar(z)); }

// Mean and standard deviation of the non-zero pixels.
std::pair<double, double> valid_stats(const cv::Mat& m) {
  cv::Scalar mean, stddev;
  cv::meanStdDev(m, mean, stddev, m > 0);
  return {mean[0], stddev[0]};
}

// --- depth.sensor_model -------------------------------------------------------------------------

TEST(DepthSensorModel, QuadraticNoiseGrowsWithTheSquareOfTheDistance) {
  ScratchDir dir;
  for (const float z : {0.5f, 2.0f}) {
    auto h = make_stage("stage: depth.sensor_model\nparams: {noise_k: 0.01, edge_threshold_m: 0}\n", dir.path());
    h.push("depth", depth_image(constant(z, 200, 200)));
    ASSERT_TRUE(h.run_frame());
    const auto [mean, sigma] = valid_stats(h.outputs_as<Image>("depth")[0]->mat);
    const double expected = 0.01 * z * z;  // 40000 samples: the sample sigma within 2 %
    EXPECT_NEAR(sigma, expected, 0.02 * expected) << z;
    EXPECT_NEAR(mean, z, 4 * expected / 200) << z;
    h.close();
    EXPECT_NEAR(h.metrics().values.at("measured_sigma_mm"), 1000 * expected, 20 * expected);
  }
}

TEST(DepthSensorModel, KinectModelFollowsNguyenEtAl) {
  ScratchDir dir;
  auto h = make_stage("stage: depth.sensor_model\nparams: {noise_model: kinect, noise_k: 0.0012, edge_threshold_m: 0}\n",
                      dir.path());
  h.push("depth", depth_image(constant(2.4f, 200, 200)));
  ASSERT_TRUE(h.run_frame());
  const double expected = 0.0012 + 0.0019 * 2.0 * 2.0;  // 8.8 mm at 2.4 m
  EXPECT_NEAR(valid_stats(h.outputs_as<Image>("depth")[0]->mat).second, expected, 0.02 * expected);
}

TEST(DepthSensorModel, SeededAndDeterministicPerCameraAndFrame) {
  ScratchDir dir;
  auto run = [&](const std::string& camera, int seed) {
    auto h = make_stage("stage: depth.sensor_model\nparams: {seed: " + std::to_string(seed) + "}\n", dir.path());
    h.push("depth", depth_image(constant(1.0f), camera));
    h.run_frame();
    return h.outputs_as<Image>("depth")[0]->mat.clone();
  };
  const cv::Mat a = run("depth1", 1), b = run("depth1", 1), c = run("depth2", 1), d = run("depth1", 2);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, d, cv::NORM_INF), 0);
}

TEST(DepthSensorModel, UnderwaterReadingIsWhatTheLinearModelCorrects) {
  ScratchDir dir;
  auto h = make_stage("stage: depth.sensor_model\nparams: {noise_model: none, underwater: true, underwater_a: 0.778, "
                      "underwater_b_m: 0.07289}\n",
                      dir.path());
  h.push("depth", depth_image(constant(0.4f)));
  ASSERT_TRUE(h.run_frame());
  const cv::Mat out = h.outputs_as<Image>("depth")[0]->mat;
  // The paper's Eq. 12 in metres: 0.778 * measured + 0.07289 gives back 0.4 m.
  EXPECT_NEAR(0.778 * out.at<float>(20, 20) + 0.07289, 0.4, 1e-6);
  EXPECT_NEAR(out.at<float>(20, 20), (0.4 - 0.07289) / 0.778, 1e-6);
}

TEST(DepthSensorModel, HolesAtEdgesOutOfRangeAndWithoutSurface) {
  ScratchDir dir;
  cv::Mat z = constant(1.0f, 20, 10);
  z.colRange(10, 20).setTo(2.0f);  // a step at column 10
  z.at<float>(5, 3) = 0.05f;       // nearer than min_range_m
  z.at<float>(2, 15) = 0.0f;       // no surface
  auto h = make_stage("stage: depth.sensor_model\nparams: {noise_model: none, edge_threshold_m: 0.1, min_range_m: 0.1}\n",
                      dir.path());
  h.push("depth", depth_image(z));
  ASSERT_TRUE(h.run_frame());
  const cv::Mat out = h.outputs_as<Image>("depth")[0]->mat;
  for (int y = 0; y < 10; ++y) {
    EXPECT_EQ(out.at<float>(y, 9), 0) << y;   // both sides of the step
    EXPECT_EQ(out.at<float>(y, 10), 0) << y;
    EXPECT_EQ(out.at<float>(y, 0), 1.0f) << y;
  }
  EXPECT_EQ(out.at<float>(5, 3), 0);
  EXPECT_EQ(out.at<float>(5, 2), 0);          // its neighbours see an edge to it
  EXPECT_EQ(out.at<float>(2, 15), 0);
  EXPECT_EQ(out.at<float>(1, 16), 0);         // next to the missing surface
  EXPECT_EQ(out.at<float>(8, 17), 2.0f);
  h.close();
  EXPECT_GT(h.metrics().values.at("edge_holes_pct"), 0);
}

TEST(DepthSensorModel, RefusesBadParametersAndImages) {
  ScratchDir dir;
  EXPECT_THAT(error_of([&] { make_stage("stage: depth.sensor_model\nparams: {min_range_m: 5, max_range_m: 2}\n", dir.path()); }),
              HasSubstr("key 'max_range_m': must be larger than min_range_m"));
  EXPECT_THAT(error_of([&] { make_stage("stage: depth.sensor_model\nparams: {noise_model: gauss}\n", dir.path()); }),
              HasSubstr("noise_model"));
  EXPECT_THAT(error_of([&] { make_stage("stage: depth.sensor_model\nparams: {noise_k: -1}\n", dir.path()); }),
              HasSubstr("noise_k"));
  auto h = make_stage("stage: depth.sensor_model\nparams: {}\n", dir.path());
  h.push("depth", depth_image(cv::Mat(4, 4, CV_16UC1, cv::Scalar(1000))));
  EXPECT_THAT(error_of([&] { h.run_frame(); }), HasSubstr("takes CV_32FC1 depth in metres"));
}

// --- depth.fit_linear and depth.correct_linear --------------------------------------------------

// Pairs measured = (true - b) / a over true depths 0.3 .. 2.7 m.
void push_biased_pairs(visionpipe::testing::StageHarness& h, double a, double b, int frames) {
  for (int f = 0; f < frames; ++f) {
    cv::Mat truth(30, 40, CV_32FC1);
    for (int y = 0; y < truth.rows; ++y)
      for (int x = 0; x < truth.cols; ++x) truth.at<float>(y, x) = static_cast<float>(0.3 + 0.06 * x + 0.001 * f);
    truth.at<float>(3, 3) = 0;  // a hole in the truth
    cv::Mat measured = (truth - b) / a;
    measured.setTo(0, truth == 0);
    measured.at<float>(7, 7) = 0;  // a hole in the reading
    h.push("measured", depth_image(measured));
    h.push("truth", depth_image(truth));
    ASSERT_TRUE(h.run_frame());
  }
}

TEST(DepthFitLinear, RecoversTheSlopeAndOffsetAndWritesTheModel) {
  ScratchDir dir;
  auto h = make_stage("stage: depth.fit_linear\nparams: {path: fit/model.yaml, stride: 1}\n", dir.path());
  push_biased_pairs(h, 0.778, 0.07289, 3);
  h.close();
  const auto m = h.metrics().values;
  EXPECT_EQ(m.at("pairs_count"), 3 * (30 * 40 - 2));
  EXPECT_NEAR(m.at("a"), 0.778, 1e-5);
  EXPECT_NEAR(m.at("b_mm"), 72.89, 1e-2);
  EXPECT_LT(m.at("rms_residual_mm"), 1e-3);  // float pairs: residuals are rounding only
  EXPECT_LT(m.at("max_residual_mm"), 1e-3);
  const std::string text = vp_test::read_text(dir / "fit/model.yaml");
  EXPECT_THAT(text, HasSubstr("depth_linear_model:"));
  EXPECT_THAT(vp_test::entries(dir / "fit"), ::testing::ElementsAre("model.yaml"));  // no temporary left

  // depth.correct_linear reads it and undoes the bias.
  auto c = make_stage("stage: depth.correct_linear\nparams: {model: fit/model.yaml}\n", dir.path());
  cv::Mat reading = constant(static_cast<float>((0.4 - 0.07289) / 0.778));
  reading.at<float>(1, 1) = 0;
  c.push("depth", depth_image(reading));
  ASSERT_TRUE(c.run_frame());
  const cv::Mat corrected = c.outputs_as<Image>("depth")[0]->mat;
  EXPECT_NEAR(corrected.at<float>(10, 10), 0.4, 1e-5);
  EXPECT_EQ(corrected.at<float>(1, 1), 0);  // a hole stays one
  c.close();
  EXPECT_NEAR(c.metrics().values.at("a"), 0.778, 1e-5);
}

// plot: the fit's picture, a PNG written at close beside the model (what compare's report shows);
// none from a run that saw no frame.
TEST(DepthFitLinear, PlotsThePairsTheLineAndTheResiduals) {
  ScratchDir dir;
  auto h = make_stage("stage: depth.fit_linear\nparams: {path: model.yaml, plot: fit.png, stride: 1}\n", dir.path());
  push_biased_pairs(h, 0.778, 0.07289, 2);
  h.close();
  const cv::Mat plot = cv::imread((dir / "fit.png").string());
  ASSERT_FALSE(plot.empty()) << "a PNG";
  EXPECT_EQ(plot.size(), cv::Size(720, 600));
  // The fitted line is drawn in red somewhere in the upper panel.
  cv::Mat red;
  cv::inRange(plot(cv::Rect(0, 0, 720, 420)), cv::Scalar(0, 0, 180), cv::Scalar(90, 90, 255), red);
  EXPECT_GT(cv::countNonZero(red), 300);
  auto empty = make_stage("stage: depth.fit_linear\nparams: {path: none.yaml, plot: none.png}\n", dir.path());
  empty.close();
  EXPECT_FALSE(std::filesystem::exists(dir / "none.png"));
}

TEST(DepthFitLinear, RefusesTooFewPairsAndBadInputs) {
  ScratchDir dir;
  {
    auto h = make_stage("stage: depth.fit_linear\nparams: {path: model.yaml}\n", dir.path());
    h.push("measured", depth_image(cv::Mat(8, 8, CV_32FC1, cv::Scalar(0))));
    h.push("truth", depth_image(constant(1.0f, 8, 8)));
    ASSERT_TRUE(h.run_frame());
    EXPECT_THAT(error_of([&] { h.close(); }), HasSubstr("0 valid (measured, true) pair(s), 2 or more needed"));
    EXPECT_FALSE(std::filesystem::exists(dir / "model.yaml"));
  }
  {
    auto h = make_stage("stage: depth.fit_linear\nparams: {path: model.yaml}\n", dir.path());
    h.push("measured", depth_image(constant(1.0f, 8, 8)));
    h.push("truth", depth_image(constant(1.0f, 8, 8)));
    ASSERT_TRUE(h.run_frame());
    EXPECT_THAT(error_of([&] { h.close(); }), HasSubstr("no slope to fit"));
  }
  {
    // A good frame, then a bad one: the run fails, and close() writes no model from half the pairs.
    auto h = make_stage("stage: depth.fit_linear\nparams: {path: model.yaml, stride: 1}\n", dir.path());
    push_biased_pairs(h, 0.9, 0.01, 1);
    h.push("measured", depth_image(constant(1.0f, 8, 8)));
    h.push("truth", depth_image(constant(1.0f, 9, 8)));
    EXPECT_THAT(error_of([&] { h.run_frame(); }), HasSubstr("measured depth is 8x8 but the true depth 9x8"));
    try {
      h.close();
    } catch (const visionpipe::Error&) {
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "model.yaml"));
  }
  EXPECT_THAT(error_of([&] { make_stage("stage: depth.fit_linear\nparams: {}\n", dir.path()); }),
              HasSubstr("required parameter 'path'"));
  EXPECT_THAT(error_of([&] { make_stage("stage: depth.fit_linear\nparams: {path: m.yaml, stride: 0}\n", dir.path()); }),
              HasSubstr("stride"));
  EXPECT_THAT(error_of([&] {
                auto h = make_stage("stage: depth.fit_linear\nparams: {path: metrics.json}\n", dir.path());
                h.push("measured", depth_image(constant(1.0f, 8, 8)));
                h.push("truth", depth_image(constant(1.0f, 8, 8)));
                h.run_frame();
              }),
              HasSubstr("the run's own metrics.json"));
}

TEST(DepthCorrectLinear, CorrectsPointsAlongTheirRays) {
  ScratchDir dir;
  auto h = make_stage("stage: depth.correct_linear\nparams: {a: 0.5, b_m: 0.1}\n", dir.path());
  Points3D p;
  p.frame = "rgb1";
  p.points = {{0.2, -0.1, 1.0}};
  p.ids = {4};
  p.covariance = {cv::Matx33d::eye() * 1e-4};
  h.push("points", p);
  ASSERT_TRUE(h.run_frame());
  const auto out = h.outputs_as<Points3D>("points")[0];
  EXPECT_NEAR(out->points[0].z, 0.6, 1e-12);  // 0.5 * 1.0 + 0.1
  EXPECT_NEAR(out->points[0].x, 0.12, 1e-12);  // same ray
  EXPECT_NEAR(out->points[0].y, -0.06, 1e-12);
  EXPECT_NEAR(out->covariance[0](0, 0), 1e-4 * 0.36, 1e-15);
  EXPECT_EQ(out->ids, std::vector<int>{4});
  EXPECT_TRUE(h.outputs("depth").empty());
  p.points = {{0, 0, -1}};
  h.push("points", p);
  EXPECT_THAT(error_of([&] { h.run_frame(); }), HasSubstr("z > 0 forward"));
}

TEST(DepthCorrectLinear, RefusesBadParametersAndModelFiles) {
  ScratchDir dir;
  vp_test::write_text(dir / "model.yaml", "depth_linear_model: {a: 0.9, b_m: 0.01}\n");
  EXPECT_THAT(error_of([&] { make_stage("stage: depth.correct_linear\nparams: {model: model.yaml, a: 0.8}\n", dir.path()); }),
              HasSubstr("give a model file or a and b_m, not both"));
  EXPECT_THAT(error_of([&] { make_stage("stage: depth.correct_linear\nparams: {a: 0}\n", dir.path()); }), HasSubstr("'a'"));
  auto open_with = [&](const std::string& text) {
    vp_test::write_text(dir / "bad.yaml", text);
    auto h = make_stage("stage: depth.correct_linear\nparams: {model: bad.yaml}\n", dir.path());
    h.push("depth", depth_image(constant(1.0f)));
    h.run_frame();
  };
  EXPECT_THAT(error_of([&] { open_with("other: 1\n"); }), HasSubstr("no 'depth_linear_model' mapping"));
  EXPECT_THAT(error_of([&] { open_with("depth_linear_model:\n  a: 0.9\n"); }), HasSubstr("bad.yaml:2: depth_linear_model has no 'b_m'"));
  EXPECT_THAT(error_of([&] { open_with("depth_linear_model:\n  a: fast\n  b_m: 0\n"); }),
              HasSubstr("bad.yaml:2: depth_linear_model.a must be a number, got 'fast'"));
  EXPECT_THAT(error_of([&] { open_with("depth_linear_model:\n  a: -1\n  b_m: 0\n"); }), HasSubstr("a must be a positive"));
  EXPECT_THAT(error_of([&] { open_with("depth_linear_model: [1\n"); }), HasSubstr("not a YAML file"));
  std::filesystem::remove(dir / "bad.yaml");
  EXPECT_THAT(error_of([&] {
                auto h = make_stage("stage: depth.correct_linear\nparams: {model: bad.yaml}\n", dir.path());
                h.push("depth", depth_image(constant(1.0f)));
                h.run_frame();
              }),
              HasSubstr("does not exist (depth.fit_linear writes one)"));
}

// --- depth.at_detections ------------------------------------------------------------------------

// A colour camera and a depth camera 25 mm to its right (both looking along body x), different
// focal lengths; the rig file gives intrinsics, the frames block the poses.
constexpr const char* kRig = R"(rig:
  cameras:
    - name: rgb
      intrinsics: {fx: 500, fy: 500, cx: 159.5, cy: 119.5, width: 320, height: 240}
    - name: tof
      intrinsics: {fx: 550, fy: 550, cx: 159.5, cy: 119.5, width: 320, height: 240}
)";
constexpr const char* kFrames = R"(frames:
  - {child: rgb, parent: body, translation: [0, 0, 0], rpy_deg: [-90, 0, -90]}
  - {child: tof, parent: body, translation: [0, -0.025, 0], rpy_deg: [-90, 0, -90]}
)";

std::string at_detections_yaml(const std::string& params) {
  return "stage: depth.at_detections\nparams: {cameras: rig.yaml, color_camera: rgb, depth_camera: tof" +
         (params.empty() ? std::string() : ", " + params) + "}\n" + kFrames;
}

Detections box(double x, double y, double w, double h, int label = 7) {
  Detections d;
  d.camera = "rgb";
  d.image_size = {320, 240};
  Detection item;
  item.box = {x, y, w, h};
  item.label = label;
  d.items.push_back(item);
  return d;
}

TEST(DepthAtDetections, RegistersAPlaneSeenByTheDepthCamera) {
  ScratchDir dir;
  vp_test::write_text(dir / "rig.yaml", kRig);
  auto h = make_stage(at_detections_yaml("surface_offset_m: 0.1"), dir.path());
  // A wall 1.5 m ahead: z = 1.5 in both cameras (same orientation). Box around the colour
  // principal point, pixels 150..169 x 110..129 (centre 159.5, 119.5).
  h.push("depth", depth_image(constant(1.5f, 320, 240), "tof"));
  h.push("detections", box(150, 110, 20, 20));
  ASSERT_TRUE(h.run_frame());
  const auto points = h.outputs_as<Points3D>("points")[0];
  ASSERT_EQ(points->points.size(), 1u);
  EXPECT_EQ(points->frame, "rgb");
  EXPECT_EQ(points->ids, std::vector<int>{7});
  EXPECT_NEAR(points->points[0].x, 0, 1e-9);
  EXPECT_NEAR(points->points[0].y, 0, 1e-9);
  EXPECT_NEAR(points->points[0].z, 1.6, 1e-6);  // the wall plus the offset along the ray
  ASSERT_EQ(points->covariance.size(), 1u);
  EXPECT_NEAR(points->covariance[0](0, 0), std::pow(0.5 * 1.6 / 500, 2), 1e-12);  // lateral: 0.5 px at 1.6 m
  // The aligned depth: the colour camera's size and name, the wall at 1.5 m where the tof sees it.
  const auto aligned = h.outputs_as<Image>("aligned_depth")[0];
  EXPECT_EQ(aligned->mat.size(), cv::Size(320, 240));
  EXPECT_EQ(aligned->camera, "rgb");
  EXPECT_FLOAT_EQ(aligned->mat.at<float>(119, 159), 1.5f);
  // Colour column u sees x = (u - 159.5) / 500 * 1.5; the tof covers x in 0.025 + [-160, 160] / 550
  // * 1.5 = [-0.411, 0.461]: the colour image's left columns (x < -0.411, u < 22) have no depth.
  EXPECT_EQ(aligned->mat.at<float>(119, 10), 0);
  EXPECT_FLOAT_EQ(aligned->mat.at<float>(119, 300), 1.5f);
}

TEST(DepthAtDetections, OffsetCameraMovesThePointByTheBaseline) {
  ScratchDir dir;
  vp_test::write_text(dir / "rig.yaml", kRig);
  auto h = make_stage(at_detections_yaml("window_fraction: 1"), dir.path());
  // A small square patch 1 m ahead, centred on the tof's optical axis: in the colour camera it is
  // 25 mm to the right (x = +0.025), at u = 159.5 + 500 * 0.025 = 172.
  cv::Mat z = constant(3.0f, 320, 240);
  z(cv::Rect(150, 110, 20, 20)).setTo(1.0f);  // tof pixels 150..169: x in [-0.0173, 0.0191] m
  h.push("depth", depth_image(z, "tof"));
  // Its colour box: u = 159.5 + 500 (x + 0.025) over x in [-0.0182, 0.0182] (pixel edges ±10 px / 550).
  h.push("detections", box(163, 111, 18, 18));
  ASSERT_TRUE(h.run_frame());
  const auto points = h.outputs_as<Points3D>("points")[0];
  ASSERT_EQ(points->points.size(), 1u);
  EXPECT_NEAR(points->points[0].z, 1.0, 1e-6);  // the wall's 3 m and the edge pixels left out
  // The box's ray (bisecting its edges' angles, 162.5 and 180.5 px) at z = 1: 12 px right of the
  // axis, within the tangent's curvature over 18 px (2e-5).
  EXPECT_NEAR(points->points[0].x, (171.5 - 159.5) / 500.0, 1e-4);
  h.close();
  EXPECT_GT(h.metrics().values.at("edge_excluded_pct"), 0);
}

TEST(DepthAtDetections, MedianResistsOutliersTheMeanDoesNot) {
  ScratchDir dir;
  vp_test::write_text(dir / "rig.yaml", kRig);
  // Isolated near returns (particles in the water, 0.5 m) over a wall at 2 m: every 4th tof pixel
  // of a region that lands over the whole box, about 7 % of its colour pixels (the nearest
  // surface wins a colour pixel, so near outliers survive registration). No edge exclusion.
  cv::Mat z = constant(2.0f, 320, 240);
  for (int y = 60; y < 180; y += 4)
    for (int x = 60; x < 240; x += 4) z.at<float>(y, x) = 0.5f;
  std::map<std::string, double> depth_of;
  for (const std::string statistic : {"median", "mean"}) {
    auto h = make_stage(at_detections_yaml("edge_threshold_m: 0, window_fraction: 1, statistic: " + statistic), dir.path());
    h.push("depth", depth_image(z, "tof"));
    h.push("detections", box(140, 100, 40, 40));
    ASSERT_TRUE(h.run_frame());
    depth_of[statistic] = h.outputs_as<Points3D>("points")[0]->points[0].z;
  }
  EXPECT_NEAR(depth_of["median"], 2.0, 1e-6);
  EXPECT_LT(depth_of["mean"], 1.95);
}

TEST(DepthAtDetections, NoPointWithoutEnoughDepth) {
  ScratchDir dir;
  vp_test::write_text(dir / "rig.yaml", kRig);
  auto h = make_stage(at_detections_yaml("min_valid_pixels: 50"), dir.path());
  h.push("depth", depth_image(cv::Mat(240, 320, CV_32FC1, cv::Scalar(0)), "tof"));
  h.push("detections", box(150, 110, 20, 20));
  ASSERT_TRUE(h.run_frame());
  EXPECT_TRUE(h.outputs_as<Points3D>("points")[0]->points.empty());
  h.close();
  EXPECT_EQ(h.metrics().values.at("no_depth_count"), 1);
  EXPECT_EQ(h.metrics().values.at("located_count"), 0);
}

// A box touching the image border is cut by it: its edges are not the object's, so no point.
TEST(DepthAtDetections, ABoxCutByTheBorderGetsNoPoint) {
  ScratchDir dir;
  vp_test::write_text(dir / "rig.yaml", kRig);
  auto h = make_stage(at_detections_yaml(""), dir.path());
  Detections three = box(150, 110, 20, 20, 1);
  three.items.push_back(box(299.5, 100, 20, 20, 2).items[0]);  // ends at pixel 319, the last: cut
  three.items.push_back(box(298.5, 100, 20, 20, 3).items[0]);  // ends at pixel 318: whole
  h.push("depth", depth_image(constant(1.5f, 320, 240), "tof"));
  h.push("detections", three);
  ASSERT_TRUE(h.run_frame());
  EXPECT_EQ(h.outputs_as<Points3D>("points")[0]->ids, (std::vector<int>{1, 3}));
  h.close();
  EXPECT_EQ(h.metrics().values.at("truncated_count"), 1);

  auto keep = make_stage(at_detections_yaml("border_margin_px: 0"), dir.path());
  keep.push("depth", depth_image(constant(1.5f, 320, 240), "tof"));
  keep.push("detections", three);
  ASSERT_TRUE(keep.run_frame());
  EXPECT_EQ(keep.outputs_as<Points3D>("points")[0]->ids.size(), 3u) << "margin 0: only boxes past the border";
}

// Robots carrying the same rig: the frames are prefixed (r2/rgb), the rig file's names are not.
TEST(DepthAtDetections, PrefixedFramesFindTheCamerasWithoutThePrefix) {
  ScratchDir dir;
  vp_test::write_text(dir / "rig.yaml", kRig);
  const std::string frames = "frames:\n  - {rig: " + (dir / "rig.yaml").string() + ", prefix: r2/, parent: r2/body}\n";
  auto h = make_stage("stage: depth.at_detections\nparams: {cameras: rig.yaml, color_camera: r2/rgb, "
                      "depth_camera: r2/tof, frame_prefix: r2/}\n" + frames, dir.path());
  Detections d = box(150, 110, 20, 20);
  d.camera = "r2/rgb";
  h.push("depth", depth_image(constant(1.5f, 320, 240), "r2/tof"));
  h.push("detections", d);
  ASSERT_TRUE(h.run_frame());
  const auto points = h.outputs_as<Points3D>("points")[0];
  EXPECT_EQ(points->frame, "r2/rgb");
  ASSERT_EQ(points->points.size(), 1u);
  EXPECT_NEAR(points->points[0].z, 1.5, 1e-6) << "both cameras at the body's origin in the rig file";
  EXPECT_THAT(error_of([&] {
                make_stage("stage: depth.at_detections\nparams: {cameras: rig.yaml, color_camera: r2/rgb, "
                           "depth_camera: r3/tof, frame_prefix: r2/}\n" + frames, dir.path());
              }),
              HasSubstr("does not start with frame_prefix 'r2/'"));
}

TEST(DepthAtDetections, RefusesBadParametersCamerasAndImages) {
  ScratchDir dir;
  vp_test::write_text(dir / "rig.yaml", kRig);
  EXPECT_THAT(error_of([&] { make_stage(at_detections_yaml("statistic: mode"), dir.path()); }), HasSubstr("statistic"));
  EXPECT_THAT(error_of([&] { make_stage(at_detections_yaml("window_fraction: 0"), dir.path()); }), HasSubstr("window_fraction"));
  EXPECT_THAT(error_of([&] {
                make_stage("stage: depth.at_detections\nparams: {cameras: rig.yaml, color_camera: rgb, depth_camera: rgb}\n" +
                               std::string(kFrames),
                           dir.path());
              }),
              HasSubstr("must differ from color_camera"));
  EXPECT_THAT(error_of([&] {
                make_stage("stage: depth.at_detections\nparams: {cameras: rig.yaml, color_camera: rgb, depth_camera: ir}\n" +
                               std::string(kFrames),
                           dir.path());
              }),
              HasSubstr("names frame 'ir', which the pipeline's frame tree does not have"));
  {  // a camera the rig file does not have
    vp_test::write_text(dir / "one.yaml", "rig:\n  cameras:\n    - name: rgb\n      intrinsics: {fx: 500, fy: 500, cx: 159.5, cy: "
                                          "119.5, width: 320, height: 240}\n");
    auto h = make_stage("stage: depth.at_detections\nparams: {cameras: one.yaml, color_camera: rgb, depth_camera: tof}\n" +
                            std::string(kFrames),
                        dir.path());
    h.push("depth", depth_image(constant(1.0f, 320, 240), "tof"));
    h.push("detections", box(150, 110, 20, 20));
    EXPECT_THAT(error_of([&] { h.run_frame(); }), HasSubstr("tof"));
  }
  auto h = make_stage(at_detections_yaml(""), dir.path());
  h.push("depth", depth_image(constant(1.0f, 160, 120), "tof"));
  h.push("detections", box(150, 110, 20, 20));
  EXPECT_THAT(error_of([&] { h.run_frame(); }), HasSubstr("the depth image is 160x120, but depth camera 'tof'"));
}

}  // namespace
