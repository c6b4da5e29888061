// stereo.lr_check and stereo.remove_small_segments through the one-stage harness: the check on
// hand-made left / right maps (both right-view conventions), on a real matcher's two views, speckle
// removal against cv::filterSpeckles, bad parameters and inputs.
#include <gtest/gtest.h>

#include <optional>
#include <random>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "../stage_test_support.hpp"
#include "synthetic_planes.hpp"

namespace {

using namespace vp_test;
using namespace vp_stereo_test;
using visionpipe::Disparity;
using visionpipe::Image;

Disparity map_of(const cv::Mat& values, int min_disparity, int num_disparities) {
  Disparity d;
  d.values = values;
  d.min_disparity = min_disparity;
  d.num_disparities = num_disparities;
  d.camera = "left";
  return d;
}

struct Filtered {
  cv::Mat values;
  visionpipe::Metrics metrics;
};

Filtered check(const std::string& params, const Disparity& left, const Disparity& right) {
  ScratchDir dir;
  auto h = make_stage("stage: stereo.lr_check\nparams: {" + params + "}\n", dir.path());
  h.push("left", left);
  h.push("right", right);
  h.run_frame();
  auto out = h.outputs_as<Disparity>("disparity");
  EXPECT_EQ(out.size(), 1u);
  Filtered f;
  if (!out.empty()) f.values = out[0]->values.clone();
  h.close();
  f.metrics = h.metrics();
  return f;
}

TEST(LeftRightCheck, KeepsConsistentPixelsOnly) {
  // Left view: background d = 2, a block at d = 6 (columns 20..29). The right view sees the block
  // at columns 14..23 and the background elsewhere; left columns 14..19 (background, d = 2) would
  // match right columns 12..17, partly covered by the block there: occluded.
  cv::Mat left(10, 40, CV_32FC1, cv::Scalar(2)), right(10, 40, CV_32FC1, cv::Scalar(2));
  left.colRange(20, 30).setTo(6);
  right.colRange(14, 24).setTo(6);
  left.at<float>(5, 35) = Disparity::kInvalid;
  const Filtered f = check("max_difference: 1", map_of(left, 0, 8), map_of(right, 0, 8));
  ASSERT_FALSE(f.values.empty());
  for (int x = 0; x < 40; ++x) {
    const float d = left.at<float>(0, x);
    const int xr = x - static_cast<int>(d);
    const bool expected = xr >= 0 && right.at<float>(0, xr) == d;
    EXPECT_EQ(Disparity::is_valid(f.values.at<float>(0, x)), expected) << "x " << x;
    if (expected) {
      EXPECT_EQ(f.values.at<float>(0, x), d);
    }
  }
  // Columns 0, 1 (match outside) and 16..19 (occluded by the block: right 14..17 hold 6) per row,
  // and nothing for the pixel that was invalid already.
  EXPECT_EQ(f.metrics.values.at("invalidated_count"), 10.0 * (2 + 4));
  EXPECT_FALSE(Disparity::is_valid(f.values.at<float>(5, 35)));
  EXPECT_EQ(f.metrics.values.at("frames_count"), 1);
  // A tolerance of 4 px lets the occluded pixels pass (|6 - 2| = 4).
  const Filtered loose = check("max_difference: 4", map_of(left, 0, 8), map_of(right, 0, 8));
  EXPECT_EQ(loose.metrics.values.at("invalidated_count"), 10.0 * 2);
}

TEST(LeftRightCheck, ReadsOpenCvsNegativeRightDisparities) {
  cv::Mat left(10, 40, CV_32FC1, cv::Scalar(2)), right(10, 40, CV_32FC1, cv::Scalar(2));
  left.colRange(20, 30).setTo(6);
  right.colRange(14, 24).setTo(6);
  const Filtered positive = check("", map_of(left, 0, 16), map_of(right, 0, 16));
  // OpenCV's right matcher (createRightMatcher) searches [-(min + num) + 1, -min] and writes -d.
  const Filtered negative = check("", map_of(left, 0, 16), map_of(-right, -15, 16));
  EXPECT_EQ(cv::countNonZero(positive.values != negative.values), 0);
  EXPECT_EQ(positive.metrics.values.at("invalidated_count"), negative.metrics.values.at("invalidated_count"));
}

TEST(LeftRightCheck, RemovesTheOccludedStripOfAMatchersTwoViews) {
  const SyntheticPair p = render_planes(cv::Size(128, 96), cv::Rect(40, 24, 48, 40), 3, 9, 10);
  ScratchDir dir;
  // Both views from stereo.sgm, then the check, as a pipeline would wire them.
  auto run_view = [&](const std::string& view) {
    auto h = make_stage("stage: stereo.sgm\nparams: {num_disparities: 16, view: " + view + "}\n", dir.path());
    h.push("left", Image{p.left, "left"});
    h.push("right", Image{p.right, "right"});
    h.run_frame();
    auto out = h.outputs_as<Disparity>("disparity");
    EXPECT_EQ(out.size(), 1u);
    Disparity d = *out[0];
    d.values = out[0]->values.clone();
    return d;
  };
  const Disparity left = run_view("left"), right = run_view("right");
  const Filtered f = check("max_difference: 1", left, right);
  int occluded = 0, occluded_invalid = 0, visible = 0, visible_kept = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 16; x < 128; ++x) {
      const float truth = p.left_truth.at<float>(y, x);
      const bool seen = p.right_truth.at<float>(y, x - static_cast<int>(truth)) == truth;
      const bool valid = Disparity::is_valid(f.values.at<float>(y, x));
      if (seen) {
        ++visible;
        visible_kept += valid;
      } else {
        ++occluded;
        occluded_invalid += !valid;
      }
    }
  EXPECT_EQ(occluded, 6 * 40);  // the strip the front plane hides: 9 - 3 columns, 40 rows
  // Most of the strip fails the check; almost every visible pixel passes.
  EXPECT_GE(occluded_invalid * 10, occluded * 7) << occluded_invalid << " of " << occluded;
  EXPECT_GE(visible_kept * 100, visible * 97) << visible_kept << " of " << visible;
}

TEST(LeftRightCheck, MapsOfDifferentSizesAreAnErrorNamingTheFrame) {
  const cv::Mat a(10, 40, CV_32FC1, cv::Scalar(2)), b(10, 41, CV_32FC1, cv::Scalar(2));
  const std::string message = error_of([&] { check("", map_of(a, 0, 8), map_of(b, 0, 8)); });
  EXPECT_NE(message.find("frame 0"), std::string::npos) << message;
  EXPECT_NE(message.find("41x10"), std::string::npos) << message;
}

TEST(SmallSegments, EqualsCvFilterSpecklesOnWholeDisparities) {
  // Blobs of random whole disparities (runs of 1-12 pixels in both directions): many small
  // segments, some large ones; a few invalid pixels.
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> value(0, 5), run(1, 12);
  cv::Mat coarse(12, 16, CV_16SC1);
  for (int y = 0; y < coarse.rows; ++y)
    for (int x = 0; x < coarse.cols; ++x) coarse.at<short>(y, x) = static_cast<short>(value(rng) * 3);
  cv::Mat fixed;
  cv::resize(coarse, fixed, cv::Size(96, 72), 0, 0, cv::INTER_NEAREST);
  for (int k = 0; k < 200; ++k) {  // single pixels one step off their neighbours
    const int x = std::uniform_int_distribution<int>(0, 95)(rng), y = std::uniform_int_distribution<int>(0, 71)(rng);
    fixed.at<short>(y, x) = static_cast<short>(fixed.at<short>(y, x) + 1);
  }
  constexpr short kInvalidFixed = -100;
  for (int k = 0; k < 50; ++k)
    fixed.at<short>(std::uniform_int_distribution<int>(0, 71)(rng), std::uniform_int_distribution<int>(0, 95)(rng)) =
        kInvalidFixed;
  for (const auto& [max_size, max_difference] : {std::pair{30, 1}, std::pair{100, 0}, std::pair{40, 3}}) {
    cv::Mat values;
    fixed.convertTo(values, CV_32FC1);
    values.setTo(Disparity::kInvalid, fixed == kInvalidFixed);
    cv::Mat reference = fixed.clone();
    cv::filterSpeckles(reference, kInvalidFixed, max_size, max_difference);
    ScratchDir dir;
    auto h = make_stage("stage: stereo.remove_small_segments\nparams: {max_size: " + std::to_string(max_size) +
                            ", max_difference: " + std::to_string(max_difference) + "}\n",
                        dir.path());
    h.push("disparity", map_of(values, 0, 16));
    h.run_frame();
    const auto out = h.outputs_as<Disparity>("disparity");
    ASSERT_EQ(out.size(), 1u);
    int removed = 0;
    for (int y = 0; y < fixed.rows; ++y)
      for (int x = 0; x < fixed.cols; ++x) {
        const bool ours_valid = Disparity::is_valid(out[0]->values.at<float>(y, x));
        const bool theirs_valid = reference.at<short>(y, x) != kInvalidFixed;
        EXPECT_EQ(ours_valid, theirs_valid) << x << "," << y << " size " << max_size;
        if (ours_valid) {
          EXPECT_EQ(out[0]->values.at<float>(y, x), static_cast<float>(fixed.at<short>(y, x)));
        }
        removed += ours_valid != (fixed.at<short>(y, x) != kInvalidFixed);
      }
    EXPECT_GT(removed, 0) << "the case removes nothing: it would not test anything";
    h.close();
    EXPECT_EQ(h.metrics().values.at("invalidated_count"), removed);
  }
}

TEST(DisparityFilters, BadParametersAreRefusedNamingTheKey) {
  ScratchDir dir;
  for (const auto& [stage, params, key] :
       {std::tuple{"stereo.lr_check", "max_difference: -1", "max_difference"},
        std::tuple{"stereo.lr_check", "max_diference: 1", "max_difference"},
        std::tuple{"stereo.remove_small_segments", "max_size: -3", "max_size"},
        std::tuple{"stereo.remove_small_segments", "max_difference: -0.5", "max_difference"}}) {
    // A lambda may not capture a structured binding (clang 14): the YAML is built outside it.
    const std::string yaml = std::string("stage: ") + stage + "\nparams: {" + params + "}\n";
    const std::string message = error_of([&] { make_stage(yaml, dir.path()); });
    EXPECT_NE(message.find(key), std::string::npos) << params << "\n" << message;
  }
}

}  // namespace
