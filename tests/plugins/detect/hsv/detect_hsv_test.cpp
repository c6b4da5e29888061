// detect.hsv through the one-stage harness, on synthetic images: coloured shapes on a noisy grey
// background. The truth is each shape's own drawn mask (its bounding rectangle and pixel count),
// so boxes are checked exactly. The background noise is uniform in [80, 120] per channel, so its
// saturation stays below (120 - 80) / 120 · 255 = 85: under every saturation threshold used here.
// The shapes' noise (±10 per channel on a saturated colour) keeps their hue within ±3 OpenCV units.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "../../stage_test_support.hpp"

using visionpipe::Detection;
using visionpipe::Detections;
using visionpipe::Image;
using vp_test::error_of;
using vp_test::make_stage;
using vp_test::ScratchDir;

namespace {

// BGR colours and their OpenCV hue (0..179).
const cv::Scalar kOrange(0, 128, 255);   // H 15
const cv::Scalar kBlue(255, 64, 0);      // H 112
const cv::Scalar kDeepRed(60, 0, 255);   // H 173 (just below the wrap)
const cv::Scalar kWarmRed(0, 30, 255);   // H 4 (just above it)

struct Scene {
  cv::Mat image;
  std::vector<cv::Mat> truth_masks;  // one per shape, in drawing order
};

cv::Mat noisy_background(cv::Size size, unsigned seed) {
  cv::RNG rng(seed);
  cv::Mat image(size, CV_8UC3);
  rng.fill(image, cv::RNG::UNIFORM, cv::Scalar::all(80), cv::Scalar::all(121));
  return image;
}

// Paints `shape` (a filled mask) in `colour` with ±10 noise per channel and records its mask.
void paint(Scene& scene, const cv::Mat& shape, const cv::Scalar& colour, unsigned seed) {
  cv::RNG rng(seed);
  cv::Mat noise(scene.image.size(), CV_16SC3);
  rng.fill(noise, cv::RNG::UNIFORM, cv::Scalar::all(-10), cv::Scalar::all(11));
  cv::Mat coloured(scene.image.size(), CV_16SC3, colour);
  coloured += noise;
  cv::Mat coloured8;
  coloured.convertTo(coloured8, CV_8UC3);  // saturates at 0 and 255
  coloured8.copyTo(scene.image, shape);
  scene.truth_masks.push_back(shape);
}

cv::Mat rect_mask(cv::Size size, cv::Rect r) {
  cv::Mat m(size, CV_8UC1, cv::Scalar(0));
  m(r).setTo(255);
  return m;
}

cv::Mat disc_mask(cv::Size size, cv::Point c, int radius) {
  cv::Mat m(size, CV_8UC1, cv::Scalar(0));
  cv::circle(m, c, radius, cv::Scalar(255), cv::FILLED, cv::LINE_8);
  return m;
}

// The SDK's box of a mask: pixel extent, origin at the centre of the top-left pixel.
cv::Rect2d box_of(const cv::Mat& mask) {
  const cv::Rect r = cv::boundingRect(mask);
  return {r.x - 0.5, r.y - 0.5, static_cast<double>(r.width), static_cast<double>(r.height)};
}

struct Run {
  std::vector<Detection> items;
  cv::Mat mask;
};

Run segment(const std::string& params, const cv::Mat& image, const ScratchDir& dir) {
  auto h = make_stage("stage: detect.hsv\nparams: " + params + "\n", dir.path());
  h.push("image", Image{image, "ceiling"});
  h.run_frame();
  const auto d = h.outputs_as<Detections>("detections");
  const auto m = h.outputs_as<Image>("mask");
  EXPECT_EQ(d.size(), 1u);
  EXPECT_EQ(m.size(), 1u);
  if (d.empty() || m.empty()) return {};
  EXPECT_EQ(d[0]->camera, "ceiling");
  EXPECT_EQ(d[0]->image_size, image.size());
  EXPECT_EQ(m[0]->mat.size(), image.size());
  EXPECT_EQ(m[0]->camera, "ceiling");
  return {d[0]->items, m[0]->mat};
}

void expect_box(const Detection& d, const cv::Rect2d& truth) {
  EXPECT_DOUBLE_EQ(d.box.x, truth.x);
  EXPECT_DOUBLE_EQ(d.box.y, truth.y);
  EXPECT_DOUBLE_EQ(d.box.width, truth.width);
  EXPECT_DOUBLE_EQ(d.box.height, truth.height);
}

}  // namespace

TEST(HsvSegment, ColouredShapesOnNoiseGiveExactBoxesAreasAndMask) {
  ScratchDir dir;
  const cv::Size size(320, 240);
  Scene scene{noisy_background(size, 1), {}};
  paint(scene, rect_mask(size, {40, 30, 25, 18}), kOrange, 2);
  paint(scene, disc_mask(size, {200, 120}, 30), kOrange, 3);
  paint(scene, rect_mask(size, {100, 170, 40, 30}), kBlue, 4);  // another colour: not found
  // No morphology here: opening would shave the one-pixel tips a rasterised disc has at its
  // extremes (the next tests cover morphology).
  const auto run = segment("{hue: [10, 20], saturation: [150, 255], value: [150, 255], open_kernel_px: 0, "
                           "close_kernel_px: 0, label: 3, label_name: ball}",
                           scene.image, dir);
  ASSERT_EQ(run.items.size(), 2u);
  // Largest first: the disc, then the rectangle.
  expect_box(run.items[0], box_of(scene.truth_masks[1]));
  expect_box(run.items[1], box_of(scene.truth_masks[0]));
  EXPECT_EQ(run.items[0].score, cv::countNonZero(scene.truth_masks[1]));
  EXPECT_EQ(run.items[1].score, 25 * 18);
  for (const Detection& d : run.items) {
    EXPECT_EQ(d.label, 3);
    EXPECT_EQ(d.label_name, "ball");
  }
  cv::Mat expected_mask = scene.truth_masks[0] | scene.truth_masks[1];
  EXPECT_EQ(cv::countNonZero(run.mask != expected_mask), 0);
  // The blue rectangle with its own hue range, default morphology (3 px opening, 5 px closing,
  // elliptic): the opening rounds off the corners but keeps every edge, so the box stays exact.
  const auto blue = segment("{hue: [105, 120], saturation: [150, 255], value: [150, 255]}", scene.image, dir);
  ASSERT_EQ(blue.items.size(), 1u);
  expect_box(blue.items[0], box_of(scene.truth_masks[2]));
}

TEST(HsvSegment, HueRangeWrapsAroundZero) {
  ScratchDir dir;
  const cv::Size size(200, 120);
  Scene scene{noisy_background(size, 5), {}};
  paint(scene, rect_mask(size, {20, 20, 30, 30}), kDeepRed, 6);    // hue 170..176
  paint(scene, rect_mask(size, {120, 50, 40, 30}), kWarmRed, 7);   // hue 1..7
  const std::string sv = "saturation: [150, 255], value: [150, 255]";
  const auto both = segment("{hue: [168, 10], " + sv + "}", scene.image, dir);
  ASSERT_EQ(both.items.size(), 2u);
  expect_box(both.items[0], box_of(scene.truth_masks[1]));  // 1200 px before 900 px
  expect_box(both.items[1], box_of(scene.truth_masks[0]));
  const auto below = segment("{hue: [168, 179], " + sv + "}", scene.image, dir);
  ASSERT_EQ(below.items.size(), 1u);
  expect_box(below.items[0], box_of(scene.truth_masks[0]));
  const auto above = segment("{hue: [0, 10], " + sv + "}", scene.image, dir);
  ASSERT_EQ(above.items.size(), 1u);
  expect_box(above.items[0], box_of(scene.truth_masks[1]));
  // A second box: orange-free hue [0, 10] plus [168, 179] again finds both.
  const auto two_boxes = segment("{hue: [0, 10], second_hue: [168, 179], " + sv + "}", scene.image, dir);
  EXPECT_EQ(two_boxes.items.size(), 2u);
  // The second box's own saturation floor above the deep red's (255 ± 10 → >= 245 needed): only
  // the first box's region is left.
  const auto strict_second =
      segment("{hue: [0, 10], second_hue: [168, 179], second_saturation: [254, 255], second_value: [254, 255], " +
                  sv + ", min_area_px: 100}",
              scene.image, dir);
  ASSERT_EQ(strict_second.items.size(), 1u);
  expect_box(strict_second.items[0], box_of(scene.truth_masks[1]));
}

TEST(HsvSegment, OpeningRemovesSpecksAndClosingJoinsASplitRegion) {
  ScratchDir dir;
  const cv::Size size(240, 160);
  Scene scene{noisy_background(size, 8), {}};
  // 40 isolated orange specks of 1 or 2x2 pixels.
  cv::Mat specks(size, CV_8UC1, cv::Scalar(0));
  cv::RNG rng(9);
  for (int i = 0; i < 40; ++i) {
    // Two statements: the order of a call's arguments is unspecified; this is gcc's (y drawn first).
    const int y = rng.uniform(5, 150);
    const cv::Point p(rng.uniform(5, 120), y);
    specks(cv::Rect(p, cv::Size(1 + i % 2, 1 + i % 2))).setTo(255);
  }
  paint(scene, specks, kOrange, 10);
  // A 40x30 block split by a one-pixel dark column at x = 180.
  cv::Mat block = rect_mask(size, {160, 60, 40, 30});
  block.col(180).setTo(0);
  paint(scene, block, kOrange, 11);
  const std::string colour = "hue: [10, 20], saturation: [150, 255], value: [150, 255], kernel_shape: rect";
  const auto raw = segment("{" + colour + ", open_kernel_px: 0, close_kernel_px: 0, min_area_px: 0, max_regions: 1000}",
                           scene.image, dir);
  cv::Mat speck_labels;
  const int speck_components = cv::connectedComponents(specks, speck_labels, 8) - 1;
  EXPECT_EQ(static_cast<int>(raw.items.size()), speck_components + 2);
  const auto cleaned = segment("{" + colour + ", open_kernel_px: 3, close_kernel_px: 3, min_area_px: 0}", scene.image, dir);
  ASSERT_EQ(cleaned.items.size(), 1u);
  expect_box(cleaned.items[0], {159.5, 59.5, 40, 30});
  EXPECT_EQ(cleaned.items[0].score, 40 * 30);  // the gap closed
  // Area limits do what opening did, without closing the gap.
  const auto by_area = segment("{" + colour + ", open_kernel_px: 0, close_kernel_px: 0, min_area_px: 5}", scene.image, dir);
  ASSERT_EQ(by_area.items.size(), 2u);
  EXPECT_EQ(by_area.items[0].score, 20 * 30);
  EXPECT_EQ(by_area.items[1].score, 19 * 30);
}

TEST(HsvSegment, AreaFillRatioScoreAndMaxRegions) {
  ScratchDir dir;
  const cv::Size size(320, 200);
  Scene scene{noisy_background(size, 12), {}};
  paint(scene, disc_mask(size, {60, 60}, 25), kOrange, 13);                  // fill ~0.79
  paint(scene, rect_mask(size, {150, 30, 60, 40}), kOrange, 14);             // fill 1, 2400 px
  cv::Mat ring = disc_mask(size, {250, 140}, 40) & ~disc_mask(size, {250, 140}, 32);
  paint(scene, ring, kOrange, 15);                                           // fill ~0.3
  const std::string colour = "hue: [10, 20], saturation: [150, 255], value: [150, 255], open_kernel_px: 0, "
                             "close_kernel_px: 0";
  const int disc = cv::countNonZero(scene.truth_masks[0]), block = 2400, annulus = cv::countNonZero(ring);
  const auto all = segment("{" + colour + "}", scene.image, dir);
  ASSERT_EQ(all.items.size(), 3u);
  EXPECT_EQ(all.items[0].score, block);
  const auto not_thin = segment("{" + colour + ", min_fill_ratio: 0.7}", scene.image, dir);
  ASSERT_EQ(not_thin.items.size(), 2u);
  for (const Detection& d : not_thin.items) EXPECT_NE(d.score, annulus);
  const auto mid = segment("{" + colour + ", min_area_px: " + std::to_string(disc) + ", max_area_px: " +
                               std::to_string(block - 1) + "}",
                           scene.image, dir);
  ASSERT_LT(annulus, disc);  // r 32..40 vs r 25: 0.36·40² vs 25²
  ASSERT_EQ(mid.items.size(), 1u);
  EXPECT_EQ(mid.items[0].score, disc);
  const auto by_fill = segment("{" + colour + ", score: fill_ratio, max_regions: 2}", scene.image, dir);
  ASSERT_EQ(by_fill.items.size(), 2u);
  EXPECT_DOUBLE_EQ(by_fill.items[0].score, 1.0);
  expect_box(by_fill.items[0], box_of(scene.truth_masks[1]));
  EXPECT_NEAR(by_fill.items[1].score, static_cast<double>(disc) / (51 * 51), 1e-12);
  expect_box(by_fill.items[1], box_of(scene.truth_masks[0]));
}

TEST(HsvSegment, FourConnectivitySplitsDiagonalNeighbours) {
  ScratchDir dir;
  const cv::Size size(100, 100);
  Scene scene{noisy_background(size, 16), {}};
  cv::Mat diagonal(size, CV_8UC1, cv::Scalar(0));
  diagonal(cv::Rect(20, 20, 10, 10)).setTo(255);
  diagonal(cv::Rect(30, 30, 10, 10)).setTo(255);  // touches the first at one corner
  paint(scene, diagonal, kOrange, 17);
  const std::string colour = "hue: [10, 20], saturation: [150, 255], value: [150, 255], open_kernel_px: 0, "
                             "close_kernel_px: 0";
  EXPECT_EQ(segment("{" + colour + ", connectivity: 8}", scene.image, dir).items.size(), 1u);
  EXPECT_EQ(segment("{" + colour + ", connectivity: 4}", scene.image, dir).items.size(), 2u);
}

TEST(HsvSegment, BgraAcceptedGreyRejectedMetricsCounted) {
  ScratchDir dir;
  const cv::Size size(80, 60);
  Scene scene{noisy_background(size, 18), {}};
  paint(scene, rect_mask(size, {10, 10, 20, 20}), kOrange, 19);
  cv::Mat bgra;
  cv::cvtColor(scene.image, bgra, cv::COLOR_BGR2BGRA);
  auto h = make_stage("stage: detect.hsv\nparams: {hue: [10, 20]}\n", dir.path());
  h.push("image", Image{bgra, "c"});
  h.run_frame();
  h.push("image", Image{noisy_background(size, 20), "c"});
  h.run_frame();
  h.close();
  const auto d = h.outputs_as<Detections>("detections");
  ASSERT_EQ(d.size(), 2u);
  ASSERT_EQ(d[0]->items.size(), 1u);
  expect_box(d[0]->items[0], {9.5, 9.5, 20, 20});
  EXPECT_TRUE(d[1]->items.empty());
  const auto m = h.metrics().values;
  EXPECT_EQ(m.at("frames_count"), 2);
  EXPECT_EQ(m.at("frames_with_region_count"), 1);
  EXPECT_EQ(m.at("regions_count"), 1);

  auto grey = make_stage("stage: detect.hsv\nparams: {}\n", dir.path());
  grey.push("image", Image{cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), "c"});
  const std::string e = error_of([&] { grey.run_frame(); });
  EXPECT_NE(e.find("frame 0"), std::string::npos) << e;
  EXPECT_NE(e.find("grey image has no hue"), std::string::npos) << e;
}

TEST(HsvSegment, BadParametersRejectedAtValidation) {
  ScratchDir dir;
  struct Case {
    const char* params;
    const char* expected;
  };
  const Case cases[] = {
      {"{hue: [5]}", "two numbers"},
      {"{hue: [5, 200]}", "hue"},
      {"{saturation: [200, 100]}", "lo must not exceed hi"},
      {"{value: [10, 300]}", "value"},
      {"{second_hue: [1, 2, 3]}", "empty or two numbers"},
      {"{second_saturation: [10, 200]}", "second_hue is empty"},
      {"{second_value: [10, 200]}", "second_hue is empty"},
      {"{blur_kernel_px: 4}", "odd"},
      {"{connectivity: 6}", "4 or 8"},
      {"{min_area_px: 100, max_area_px: 50}", "at least min_area_px"},
      {"{score: perimeter}", "fill_ratio"},
      {"{min_fill_ratio: 1.5}", "min_fill_ratio"},
      {"{max_regions: 0}", "max_regions"},
      {"{colour: red}", "no parameter 'colour'"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of([&] { make_stage(std::string("stage: detect.hsv\nparams: ") + c.params + "\n", dir.path()); });
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.params << ": " << e;
  }
}
