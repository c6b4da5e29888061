// stereo.ncc through the one-stage harness: its winners equal a brute-force ZNCC written here
// independently; it is invariant to the right camera's gain and offset; the left-right check
// removes occluded pixels; the map does not depend on the number of threads; ROI and right view;
// accuracy bounds on the shared Middlebury pairs; bad parameters and inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <optional>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/geometry_types.hpp>

#include "../stage_test_support.hpp"
#include "matcher_test_support.hpp"
#include "middlebury_score.hpp"
#include "stereo_test_data.hpp"

namespace {

using namespace vp_test;
using namespace vp_stereo_test;
using visionpipe::Disparity;
using visionpipe::Image;

std::optional<Matched> match(const std::string& params, const cv::Mat& left, const cv::Mat& right,
                             const visionpipe::Roi* roi = nullptr) {
  return run_matcher("stereo.ncc", params, left, right, roi);
}

// A smoothed random texture (so that windows of neighbouring disparities differ smoothly).
cv::Mat texture(cv::Size size, int seed) {
  cv::Mat noise(size, CV_8UC1);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::Mat smooth;
  cv::GaussianBlur(noise, smooth, cv::Size(3, 3), 0.8);
  return smooth;
}

// The right image of a fronto-parallel plane at integer disparity d: right(x) = left(x + d).
cv::Mat shifted(const cv::Mat& left, int d) {
  cv::Mat right(left.size(), left.type(), cv::Scalar(0));
  left.colRange(d, left.cols).copyTo(right.colRange(0, left.cols - d));
  return right;
}

// ZNCC winner of left pixel (x, y), directly from the definition (BORDER_REFLECT_101 padding,
// candidates inside the right image, windows with zero variance not scored). nullopt = none.
std::optional<int> brute_force_winner(const cv::Mat& left, const cv::Mat& right, int x, int y, int block, int min_d, int num_d) {
  const int half = block / 2;
  const auto at = [](const cv::Mat& m, int xx, int yy) {
    return static_cast<double>(m.at<std::uint8_t>(cv::borderInterpolate(yy, m.rows, cv::BORDER_REFLECT_101),
                                                  cv::borderInterpolate(xx, m.cols, cv::BORDER_REFLECT_101)));
  };
  int best = -1;
  double best_score = -3;
  for (int k = 0; k < num_d; ++k) {
    const int xr = x - (min_d + k);
    if (xr < 0 || xr >= right.cols) continue;
    double ml = 0, mr = 0;
    for (int dy = -half; dy <= half; ++dy)
      for (int dx = -half; dx <= half; ++dx) {
        ml += at(left, x + dx, y + dy);
        mr += at(right, xr + dx, y + dy);
      }
    ml /= block * block;
    mr /= block * block;
    double cov = 0, vl = 0, vr = 0;
    for (int dy = -half; dy <= half; ++dy)
      for (int dx = -half; dx <= half; ++dx) {
        const double a = at(left, x + dx, y + dy) - ml, b = at(right, xr + dx, y + dy) - mr;
        cov += a * b;
        vl += a * a;
        vr += b * b;
      }
    if (vl <= 0 || vr <= 0) continue;
    const double score = cov / std::sqrt(vl * vr);
    if (score > best_score) {
      best_score = score;
      best = k;
    }
  }
  if (best < 0) return std::nullopt;
  return min_d + best;
}

bool bit_identical(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  return true;
}

}  // namespace

TEST(StereoNcc, WinnersEqualABruteForceZncc) {
  const cv::Mat left = texture({48, 36}, 1), right = texture({48, 36}, 2);
  // Unrelated images: the winners are arbitrary, so every pixel tests the arithmetic.
  const auto m = match("num_disparities: 12, min_disparity: -2, block_size: 5, min_stddev: 0, "
                       "disp12_max_diff: -1, subpixel: false, min_correlation: -1",
                       left, right);
  ASSERT_TRUE(m);
  int compared = 0;
  for (int y = 0; y < left.rows; ++y)
    for (int x = 0; x < left.cols; ++x) {
      const std::optional<int> expected = brute_force_winner(left, right, x, y, 5, -2, 12);
      const float got = m->disparity.values.at<float>(y, x);
      if (!expected) {
        EXPECT_FALSE(Disparity::is_valid(got)) << x << "," << y;
        continue;
      }
      ASSERT_EQ(got, static_cast<float>(*expected)) << "at (" << x << ", " << y << ")";
      ++compared;
    }
  EXPECT_GT(compared, left.rows * (left.cols - 10));
}

TEST(StereoNcc, ShiftedTextureWithAnotherGainAndOffsetIsMatchedExactly) {
  const cv::Mat left = texture({120, 80}, 3);
  cv::Mat right;
  shifted(left, 7).convertTo(right, CV_8U, 0.6, 40);  // darker, lower-contrast right camera
  const auto m = match("num_disparities: 16, block_size: 7, subpixel: false", left, right);
  ASSERT_TRUE(m);
  // Left pixels whose window lies inside the shifted part (x - 7 >= 0, x + 3 < width - 7 - ...).
  int exact = 0, checked = 0;
  for (int y = 4; y < left.rows - 4; ++y)
    for (int x = 7 + 4; x < left.cols - 7 - 4; ++x) {
      ++checked;
      exact += m->disparity.values.at<float>(y, x) == 7.0f;
    }
  EXPECT_EQ(exact, checked);
  // The first 7 columns have no partner in the right image: nothing or a failed check.
  for (int y = 0; y < left.rows; ++y)
    for (int x = 0; x < 7; ++x) EXPECT_NE(m->disparity.values.at<float>(y, x), 7.0f);
}

TEST(StereoNcc, SubpixelRefinementFindsAHalfPixelShift) {
  // right(x) = left(x + 6.5), resampled linearly from a texture smoothed enough for it.
  cv::Mat noise(90, 140, CV_8UC1), left, right;
  cv::RNG(11).fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(noise, left, cv::Size(0, 0), 1.5);
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 6.5, 0, 1, 0);
  cv::warpAffine(left, right, shift, left.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REFLECT_101);
  const auto refined = match("num_disparities: 16, block_size: 9", left, right);
  const auto whole = match("num_disparities: 16, block_size: 9, subpixel: false", left, right);
  ASSERT_TRUE(refined && whole);
  double refined_error = 0, whole_error = 0;
  int n = 0;
  for (int y = 5; y < left.rows - 5; ++y)
    for (int x = 12; x < left.cols - 12; ++x) {
      const float r = refined->disparity.values.at<float>(y, x), w = whole->disparity.values.at<float>(y, x);
      ASSERT_TRUE(Disparity::is_valid(r) && Disparity::is_valid(w)) << x << "," << y;
      refined_error += std::abs(r - 6.5);
      whole_error += std::abs(w - 6.5);
      ++n;
    }
  std::cout << "[ figures  ] half-pixel shift: mean |d - 6.5| " << refined_error / n << " px refined, "
            << whole_error / n << " px integer\n";
  EXPECT_NEAR(whole_error / n, 0.5, 1e-9);  // every integer winner is 6 or 7
  EXPECT_LT(refined_error / n, 0.15);
}

TEST(StereoNcc, LeftRightCheckRemovesTheOccludedStrip) {
  // A foreground square at disparity 12 over a background at 4: the background strip left of
  // the square is seen by the left camera only.
  const cv::Size size(160, 100);
  const cv::Mat back = texture(size, 4), front = texture(size, 5);
  cv::Mat left = back.clone(), right = shifted(back, 4);
  const cv::Rect square(70, 30, 50, 40);
  front(square).copyTo(left(square));
  front(square).copyTo(right(square - cv::Point(12, 0)));
  const auto checked = match("num_disparities: 16, block_size: 7, disp12_max_diff: 0, subpixel: false", left, right);
  const auto unchecked = match("num_disparities: 16, block_size: 7, disp12_max_diff: -1, subpixel: false", left, right);
  ASSERT_TRUE(checked && unchecked);
  EXPECT_GT(checked->metrics.values.at("lr_check_invalidated_count"), 0);
  EXPECT_EQ(unchecked->metrics.values.at("lr_check_invalidated_count"), 0);
  // The right camera sees the square at x in [58, 108); the background there, left x - 4 in
  // [58, 108), is hidden from it: left x in [62, 70), just left of the square, has no partner.
  int strip = 0, strip_invalid_checked = 0, strip_invalid_unchecked = 0;
  for (int y = square.y + 4; y < square.br().y - 4; ++y)
    for (int x = 62; x < 68; ++x) {
      ++strip;
      strip_invalid_checked += !Disparity::is_valid(checked->disparity.values.at<float>(y, x));
      strip_invalid_unchecked += !Disparity::is_valid(unchecked->disparity.values.at<float>(y, x));
    }
  EXPECT_EQ(strip_invalid_unchecked, 0);
  EXPECT_GT(strip_invalid_checked, strip * 3 / 4);
  // Away from the edges both views agree: inside the square d = 12, in the background d = 4.
  EXPECT_EQ(checked->disparity.values.at<float>(50, 95), 12.0f);
  EXPECT_EQ(checked->disparity.values.at<float>(50, 30), 4.0f);
}

TEST(StereoNcc, TheMapDoesNotDependOnTheNumberOfThreads) {
  VP_REQUIRE_SHARED_DATA();
  const auto [left, right] = read_pair(middlebury_scenes()[0]);
  const int threads = cv::getNumThreads();
  std::optional<Matched> reference;
  for (const int n : {8, 3, 2, 1}) {  // 1 last: TBB keeps the smallest limit asked for
    cv::setNumThreads(n);
    const auto m = match("num_disparities: 16, block_size: 9", left, right);
    ASSERT_TRUE(m);
    if (!reference) reference = m;
    EXPECT_TRUE(bit_identical(m->disparity.values, reference->disparity.values)) << n << " threads";
    EXPECT_EQ(m->metrics.values, reference->metrics.values) << n << " threads";
  }
  cv::setNumThreads(threads);
}

TEST(StereoNcc, RightViewIsConsistentWithTheLeftView) {
  const cv::Mat left = texture({120, 80}, 6);
  const cv::Mat right = shifted(left, 5);
  const auto m = match("num_disparities: 16, block_size: 7, view: right, subpixel: false", left, right);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->disparity.camera, "right");
  // Right pixel x sees left x + 5; inside, away from the borders, the right map is 5.
  for (int y = 4; y < left.rows - 4; ++y)
    for (int x = 4; x < left.cols - 5 - 4 - 7; ++x)
      ASSERT_EQ(m->disparity.values.at<float>(y, x), 5.0f) << x << "," << y;
}

TEST(StereoNcc, RoiEqualsTheFullMatchInsideAndMatchesNothingElse) {
  const cv::Mat left = texture({200, 120}, 7);
  const cv::Mat right = shifted(left, 9);
  const visionpipe::Roi roi{cv::Rect(80, 40, 50, 30), "left"};
  const auto full = match("num_disparities: 16, block_size: 7", left, right);
  const auto part = match("num_disparities: 16, block_size: 7", left, right, &roi);
  ASSERT_TRUE(full && part);
  EXPECT_EQ(part->metrics.values.at("roi_frames_count"), 1);
  EXPECT_TRUE(bit_identical(part->disparity.values(roi.rect), full->disparity.values(roi.rect)));
  cv::Mat outside = part->disparity.values.clone();
  outside(roi.rect).setTo(Disparity::kInvalid);
  EXPECT_EQ(cv::countNonZero(outside != Disparity::kInvalid), 0);
  const visionpipe::Roi empty{cv::Rect(500, 500, 10, 10), "left"};
  const auto none = match("num_disparities: 16, block_size: 7", left, right, &empty);
  ASSERT_TRUE(none);
  EXPECT_EQ(cv::countNonZero(none->disparity.values != Disparity::kInvalid), 0);
}

TEST(StereoNcc, TexturelessWindowsAreInvalidAndCounted) {
  cv::Mat left = texture({100, 60}, 8);
  left(cv::Rect(40, 10, 40, 40)).setTo(cv::Scalar(128));  // a flat patch
  const cv::Mat right = shifted(left, 3);
  const auto m = match("num_disparities: 16, block_size: 5, min_stddev: 1", left, right);
  ASSERT_TRUE(m);
  EXPECT_FALSE(Disparity::is_valid(m->disparity.values.at<float>(30, 60)));
  EXPECT_GE(m->metrics.values.at("low_texture_invalidated_count"), 36.0 * 36.0);
}

// The accuracy bound on the shared Middlebury pairs, native size, grey, block 9, the default
// checks (left-right 1 px, min_stddev 1, sub-pixel). Measured (bad > 1 px, holes counted as bad /
// among the pixels with a disparity / density): tsukuba 17.6 / 8.9 / 90.5 %, venus 10.7 / 3.1 /
// 92.2 %, sawtooth 5.7 / 3.9 / 98.1 %, map 3.1 / 1.4 / 98.3 %, cones 12.0 / 6.5 / 94.1 %, teddy
// 17.9 / 10.6 / 91.9 %. The matcher is deterministic (the same figures on every machine and
// thread count), so the bounds are the figures plus 1.5-2 points: room for a change of rounding,
// not for a real loss. Why not lower: a 9x9 window that straddles a depth edge takes the nearer
// surface's disparity (disc regions), textureless windows (tsukuba's lamp shade and table, teddy's
// background) are refused or match anywhere, and the left-right check turns the pixels it refuses
// (about 6-10 %) into holes, which this score counts as bad; among the pixels it keeps, it halves
// the errors (checked below against the same match without the check).
TEST(StereoNcc, MiddleburyAccuracyBounds) {
  VP_REQUIRE_SHARED_DATA();
  struct Bound {
    std::string scene, mask;
    double max_bad_pct, max_bad_of_valid_pct;
  };
  const Bound bounds[] = {
      {"tsukuba", "nonocc.png", 19.0, 10.5}, {"venus", "nonocc.png", 12.5, 4.5}, {"sawtooth", "nonocc-lr.png", 7.0, 5.0},
      {"map", "nonocc-lr.png", 4.5, 2.5},    {"cones", "nonocc.png", 13.5, 8.0}, {"teddy", "nonocc.png", 19.5, 12.0},
  };
  for (const auto& b : bounds) {
    const MiddleburyScene* scene = &middlebury_scene(b.scene);
    const auto [left, right] = read_pair(*scene);
    const std::string range = "num_disparities: " + std::to_string(scene->num_disparities);
    const auto checked = match(range + ", block_size: 9", left, right);
    const auto unchecked = match(range + ", block_size: 9, disp12_max_diff: -1", left, right);
    ASSERT_TRUE(checked && unchecked);
    const Score with = score(*scene, checked->disparity.values, b.mask);
    const Score without = score(*scene, unchecked->disparity.values, b.mask);
    std::cout << "[ figures  ] stereo.ncc " << b.scene << " " << b.mask << ": bad>1px " << with.bad_pct
              << " % (holes counted), " << with.bad_of_valid_pct << " % of the " << with.density_pct
              << " % with a disparity; without the left-right check " << without.bad_pct << " %, "
              << without.bad_of_valid_pct << " % of " << without.density_pct << " %\n";
    EXPECT_LT(with.bad_pct, b.max_bad_pct) << b.scene;
    EXPECT_LT(with.bad_of_valid_pct, b.max_bad_of_valid_pct) << b.scene;
    // What the check is for: the pixels it keeps are right more often than without it.
    EXPECT_LT(with.bad_of_valid_pct, without.bad_of_valid_pct) << b.scene;
  }
}

TEST(StereoNcc, BadParametersAreRefusedAtValidationNamingTheKey) {
  expect_refused("stereo.ncc", {
      {"block_size: 4", "block_size", "odd"},
      {"block_size: 1", "block_size", ""},
      {"block_size: 53", "block_size", ""},
      {"num_disparities: 0", "num_disparities", ""},
      {"min_correlation: 1.5", "min_correlation", ""},
      {"min_stddev: -1", "min_stddev", ""},
      {"disp12_max_diff: -2", "disp12_max_diff", ""},
      {"view: middle", "view", ""},
      {"subpixel: 3", "subpixel", ""},
      {"block_sise: 9", "block_size", "did you mean"},
  });
}

TEST(StereoNcc, InputErrorsNameTheFrame) {
  expect_pair_errors_name_the_frame([](const std::string& params, const cv::Mat& l, const cv::Mat& r) { match(params, l, r); });
  std::string message;
  const cv::Mat a(40, 60, CV_8UC1, cv::Scalar(1));
  const cv::Mat tiny(6, 60, CV_8UC1, cv::Scalar(1));
  message = error_of([&] { match("num_disparities: 16, block_size: 9", tiny, tiny); });
  EXPECT_NE(message.find("block_size = 9"), std::string::npos) << message;
  const visionpipe::Roi roi{cv::Rect(0, 0, 10, 10), "left"};
  message = error_of([&] { match("view: right", a, a, &roi); });
  EXPECT_NE(message.find("ROI"), std::string::npos) << message;
}
