// stereo.sgm through the one-stage harness (synthetic planes with exact truth, both views, a
// radiometric change of the right view, thread independence, bad parameters and inputs, accuracy
// bounds on the shared Middlebury pairs and on a radiometrically altered one) and its census
// transform directly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <optional>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../stage_test_support.hpp"
#include "data_terms.hpp"
#include "matcher_test_support.hpp"
#include "middlebury_score.hpp"
#include "stereo_test_data.hpp"
#include "synthetic_planes.hpp"

namespace {

using namespace vp_test;
using namespace vp_stereo_test;
using visionpipe::Disparity;
using visionpipe::Image;

std::optional<Matched> match(const std::string& params, const cv::Mat& left, const cv::Mat& right) {
  return run_matcher("stereo.sgm", params, left, right);
}

const cv::Size kSize(128, 96);
const cv::Rect kFront(40, 24, 48, 40);

TEST(StereoSgm, SyntheticPlanesAreRecovered) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 9, 1, /*noise_sigma=*/2.0);
  const auto m = match("num_disparities: 16", p.left, p.right);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->disparity.min_disparity, 0);
  EXPECT_EQ(m->disparity.num_disparities, 16);
  EXPECT_EQ(m->disparity.camera, "left");
  const double bad = bad_percent(m->disparity.values, p.left_truth, p.right_truth, -1);
  std::cout << "[ figures  ] stereo.sgm synthetic planes: " << bad << " % bad > 1 px\n";
  // Two textured planes, noise of sigma 2: only the occlusion edges and the 2-px census border may
  // be off (measured 0.06 %); 2 % leaves room for a band along the depth edges.
  EXPECT_LT(bad, 2.0);
  EXPECT_EQ(m->metrics.values.at("frames_count"), 1);
  EXPECT_GT(m->metrics.values.at("sgm_memory_bytes"), 6.0 * 16 * kSize.area());
}

TEST(StereoSgm, RightViewMatchesTheRightTruth) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 9, 3);
  const auto m = match("num_disparities: 16, view: right", p.left, p.right);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->disparity.camera, "right");
  EXPECT_LT(bad_percent(m->disparity.values, p.right_truth, p.left_truth, +1), 2.0);
}

TEST(StereoSgm, SubpixelOffGivesWholeDisparitiesAndBordersAreInvalid) {
  const SyntheticPair p = render_planes(kSize, kFront, 6, 11, 4);
  const auto m = match("num_disparities: 8, min_disparity: 5, subpixel: false", p.left, p.right);
  ASSERT_TRUE(m);
  EXPECT_LT(bad_percent(m->disparity.values, p.left_truth, p.right_truth, -1), 2.0);
  // Columns 0..4 have no candidate inside the right image (x - 5 < 0).
  EXPECT_EQ(cv::countNonZero(m->disparity.values.colRange(0, 5) != Disparity::kInvalid), 0);
  for (int y = 0; y < kSize.height; ++y)
    for (int x = 5; x < kSize.width; ++x) {
      const float v = m->disparity.values.at<float>(y, x);
      if (Disparity::is_valid(v)) {
        EXPECT_EQ(v, std::round(v)) << x << "," << y;
      }
    }
}

// Census compares the order of intensities, so a gain, gamma and black-level change of the right
// view leaves it (but for clipping) unchanged; Birchfield–Tomasi compares raw intensities.
TEST(StereoSgm, CensusIsRobustToARadiometricChangeOfTheRightView) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 9, 5, /*noise_sigma=*/2.0);
  const cv::Mat altered = radiometrically_altered(p.right, 1.3, 0.8, 4);
  const auto census = match("num_disparities: 16", p.left, altered);
  const auto bt = match("num_disparities: 16, data_term: bt, p1: 2, p2: 24", p.left, altered);
  ASSERT_TRUE(census && bt);
  for (const char* term : {"rank", "zncc"}) {
    const auto m = match(std::string("num_disparities: 16, data_term: ") + term, p.left, altered);
    ASSERT_TRUE(m);
    const double bad = bad_percent(m->disparity.values, p.left_truth, p.right_truth, -1);
    std::cout << "[ figures  ] right view altered, " << term << ": " << bad << " % bad > 1 px\n";
    // Measured: rank 0.10 %, zncc 0.98 % (gamma is not affine: ZNCC is invariant only to a line's
    // worth of it inside a window); both far below bt's collapse.
    EXPECT_LT(bad, std::string(term) == "rank" ? 1.0 : 2.0) << term;
  }
  const double census_bad = bad_percent(census->disparity.values, p.left_truth, p.right_truth, -1);
  const double bt_bad = bad_percent(bt->disparity.values, p.left_truth, p.right_truth, -1);
  std::cout << "[ figures  ] right view gain 1.3, gamma 0.8, +4: census " << census_bad << " %, bt " << bt_bad
            << " % bad > 1 px\n";
  // Measured: census 0.09 %, bt 95 %.
  EXPECT_LT(census_bad, 1.0);
  EXPECT_GT(bt_bad, 50.0);
}

TEST(StereoSgm, CensusTransformIsInvariantToMonotonicChanges) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 9, 6);
  cv::Mat capped;
  cv::min(p.left, 200, capped);
  // Strictly increasing, no clipping (<= 240; a gamma curve, then + 40 grey levels): the order of
  // any two pixels is kept, so is every census string.
  cv::Mat curve(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) curve.at<unsigned char>(i) = static_cast<unsigned char>(std::min(i + 40, 255));
  cv::Mat raised;
  cv::LUT(capped, curve, raised);
  std::vector<std::uint64_t> a, b;
  visionpipe::stereo::census_transform(capped, 5, a);
  visionpipe::stereo::census_transform(raised, 5, b);
  EXPECT_EQ(a, b);
  // Bit layout: a pixel brighter than its 24 neighbours has every bit set, a darker one none.
  cv::Mat dot(9, 9, CV_8UC1, cv::Scalar(100));
  dot.at<unsigned char>(4, 4) = 200;
  visionpipe::stereo::census_transform(dot, 5, a);
  EXPECT_EQ(a[4 * 9 + 4], (std::uint64_t{1} << 24) - 1);
  dot.at<unsigned char>(4, 4) = 10;
  visionpipe::stereo::census_transform(dot, 5, a);
  EXPECT_EQ(a[4 * 9 + 4], 0u);
  EXPECT_EQ(visionpipe::stereo::census_bits(7), 48);
  EXPECT_THROW(visionpipe::stereo::census_transform(dot, 9, a), visionpipe::Error);
}

TEST(StereoSgm, TheMapDoesNotDependOnTheNumberOfThreads) {
  const SyntheticPair p = render_planes(cv::Size(200, 150), cv::Rect(60, 40, 70, 60), 4, 13, 7, 4.0);
  const int threads = cv::getNumThreads();
  std::optional<Matched> reference;
  for (const int n : {4, 2, 1}) {  // 1 last: TBB keeps the smallest limit asked for
    cv::setNumThreads(n);
    const auto m = match("num_disparities: 24", p.left, p.right);
    ASSERT_TRUE(m);
    if (!reference) reference = m;
    EXPECT_EQ(std::memcmp(m->disparity.values.data, reference->disparity.values.data,
                          m->disparity.values.total() * sizeof(float)),
              0)
        << n << " threads";
  }
  cv::setNumThreads(threads);
}

TEST(StereoSgm, BadParametersAreRefusedNamingTheKey) {
  expect_refused("stereo.sgm", {
      {"num_disparities: 1", "num_disparities", ""},
      {"p1: -1", "p1", ""},
      {"p2: 8000", "p2", ""},
      {"p1: 10, p2: 5", "p2", "at least p1"},
      {"census_window: 4", "census_window", "odd"},
      {"census_window: 9", "census_window", ""},
      {"data_term: sad", "data_term", ""},
      {"data_term: ssd", "data_term", "census"},
      {"rank_window: 4", "rank_window", "odd"},
      {"rank_window: 17", "rank_window", ""},
      {"zncc_window: 1", "zncc_window", ""},
      {"zncc_window: 6", "zncc_window", "odd"},
      {"zncc_window: 17", "zncc_window", ""},
      {"median_filter: 3", "median_filter", ""},
      {"uniqueness_ratio: 100", "uniqueness_ratio", ""},
      {"p2_intensity_scale: -1", "p2_intensity_scale", ""},
      {"view: middle", "view", ""},
      {"p_1: 3", "p1", "did you mean"},
      {"smoothness_width: -1", "smoothness_width", ""},
  });
}

// p2 is given for a pair smoothness_width pixels wide and grows with the pair's width; it never
// falls below p1; smoothness_width 0 keeps it as given. The map follows the p2 used.
TEST(StereoSgm, P2ScalesWithThePairsWidth) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 9, 1, /*noise_sigma=*/2.0);
  const auto scaled = match("num_disparities: 16, p2: 64, smoothness_width: 64", p.left, p.right);
  const auto explicit_p2 = match("num_disparities: 16, p2: 128, smoothness_width: 0", p.left, p.right);
  const auto narrow = match("num_disparities: 16, p1: 20, p2: 64, smoothness_width: 1024", p.left, p.right);
  ASSERT_TRUE(scaled && explicit_p2 && narrow);
  EXPECT_EQ(scaled->metrics.values.at("sgm_p2"), 128);  // 64 * 128 / 64
  EXPECT_EQ(explicit_p2->metrics.values.at("sgm_p2"), 128);
  EXPECT_EQ(cv::countNonZero(scaled->disparity.values != explicit_p2->disparity.values), 0);
  EXPECT_EQ(narrow->metrics.values.at("sgm_p2"), 20);  // 64 * 128 / 1024 = 8, held at p1
}

TEST(StereoSgm, InputErrorsNameTheFrame) {
  expect_pair_errors_name_the_frame([](const std::string& params, const cv::Mat& l, const cv::Mat& r) { match(params, l, r); });
}

// --- real data ---------------------------------------------------------------------------------

// stereo.sgm at its defaults on the six shared pairs at native size, grey (invalid counted as bad;
// nonocc, or nonocc-lr for sawtooth and map). The matcher is deterministic, so each bound is the
// measured figure plus about 1 point: room for a change of rounding, not for a real loss.
TEST(StereoSgm, MiddleburyAccuracyBounds) {
  VP_REQUIRE_SHARED_DATA();
  struct Bound {
    std::string scene, mask;
    double max_bad_pct;
  };
  // Measured with the defaults (census 5x5, P1 20, P2 64 at 320 px scaled to the width, adapted
  // with T = 16, no uniqueness test, 3x3 median): 4.38, 0.80, 0.82, 0.23, 3.26, 5.81 % (P2 as
  // given: 4.33, 0.85, 0.91, 0.20, 3.31, 5.95 %; without the median: 5.62, 0.99, 1.05, 0.29, 3.52,
  // 6.42 %). ELAS (the anchor): 5.28, 4.60, 3.12, 4.32, 7.07, 11.27 %: the
  // bounds below it on every pair say stereo.sgm beats it on all six.
  const Bound bounds[] = {
      {"tsukuba", "nonocc.png", 5.25}, {"venus", "nonocc.png", 1.75}, {"sawtooth", "nonocc-lr.png", 1.75},
      {"map", "nonocc-lr.png", 0.75},  {"cones", "nonocc.png", 4.25}, {"teddy", "nonocc.png", 7.0},
  };
  for (const auto& b : bounds) {
    const MiddleburyScene& scene = middlebury_scene(b.scene);
    const auto [left, right] = read_pair(scene);
    const auto m = match("num_disparities: " + std::to_string(scene.num_disparities), left, right);
    ASSERT_TRUE(m);
    const Score s = score(scene, m->disparity.values, b.mask);
    std::cout << "[ figures  ] stereo.sgm " << b.scene << " " << b.mask << ": bad>1px " << s.bad_pct << " % ("
              << s.bad_of_valid_pct << " % of the " << s.density_pct << " % with a disparity)\n";
    EXPECT_LT(s.bad_pct, b.max_bad_pct) << b.scene;
  }
}

// Tsukuba with the right view's gain, gamma and black level changed (as radiometric.yaml, without
// the vignetting): census keeps stereo.sgm within a few points of the unaltered figure.
TEST(StereoSgm, TsukubaWithAnAlteredRightViewStaysAccurate) {
  VP_REQUIRE_SHARED_DATA();
  const MiddleburyScene& scene = middlebury_scene("tsukuba");
  const auto [left, right] = read_pair(scene);
  const auto plain = match("num_disparities: 16", left, right);
  const auto altered = match("num_disparities: 16", left, radiometrically_altered(right, 1.3, 0.8, 4));
  ASSERT_TRUE(plain && altered);
  const double plain_bad = score(scene, plain->disparity.values, "nonocc.png").bad_pct;
  const double altered_bad = score(scene, altered->disparity.values, "nonocc.png").bad_pct;
  std::cout << "[ figures  ] stereo.sgm tsukuba right view altered: " << plain_bad << " -> " << altered_bad
            << " % bad > 1 px\n";
  // Measured 4.38 -> 4.56 % (P2 as given 4.33 -> 4.63 %; 5.62 -> 6.01 % before the median filter): census changes only where
  // the gain clips or rounding merges grey levels. 1.5 points of room; Birchfield-Tomasi loses
  // almost everything here (stereo.gc with bt: above 90 %, radiometric-gc.yaml).
  EXPECT_LT(altered_bad, plain_bad + 1.5);
  EXPECT_LT(altered_bad, 6.0);
}

// The rank and ZNCC terms of stereo.sgm (p1, p2 at their census defaults) on the six pairs, plain
// and with the right view altered as above: census wins everywhere, which is why it stays the
// default (census, MiddleburyAccuracyBounds: 4.38, 0.80, 0.82, 0.23, 3.26, 5.81 %). Measured,
// plain / altered (gain, gamma and black level; no vignetting): rank 5x5 5.87/9.97, 1.07/1.11,
// 1.23/1.23, 0.29/2.52, 3.99/4.88, 6.20/11.66 %; zncc 5x5 5.96/7.48, 1.59/1.58, 1.89/1.89,
// 0.81/1.62, 5.19/5.30, 8.67/11.20 % (P2 scaled to the width; as given, rank 5.47/9.69 ... and
// zncc 6.01/7.91 ... on tsukuba). Each bound is the larger figure plus about 1 point; all
// are far below what bt gives on the altered pair (above 50 %), so a term that lost its
// invariance fails.
TEST(StereoSgm, RankAndZnccTermsOnTheSixPairs) {
  VP_REQUIRE_SHARED_DATA();
  struct Bound {
    std::string scene, mask;
    double rank_max_pct, zncc_max_pct;
  };
  const Bound bounds[] = {
      {"tsukuba", "nonocc.png", 10.75, 9.0}, {"venus", "nonocc.png", 2.0, 2.75},
      {"sawtooth", "nonocc-lr.png", 2.25, 3.0}, {"map", "nonocc-lr.png", 3.25, 2.5},
      {"cones", "nonocc.png", 5.75, 6.5},     {"teddy", "nonocc.png", 12.75, 13.0},
  };
  for (const auto& b : bounds) {
    const MiddleburyScene& scene = middlebury_scene(b.scene);
    const ScenePair pair = read_pair(scene);
    const cv::Mat altered = radiometrically_altered(pair.right, 1.3, 0.8, 4);
    const std::string range = "num_disparities: " + std::to_string(scene.num_disparities);
    for (const char* term : {"rank", "zncc"}) {
      const double bound = std::string(term) == "rank" ? b.rank_max_pct : b.zncc_max_pct;
      for (const cv::Mat* right : {&pair.right, &altered}) {
        const auto m = match(range + ", data_term: " + term + ", " + term + "_window: 5", pair.left, *right);
        ASSERT_TRUE(m);
        const double bad = score(scene, m->disparity.values, b.mask).bad_pct;
        std::cout << "[ figures  ] stereo.sgm " << term << " " << b.scene << (right == &altered ? " altered" : "")
                  << ": bad>1px " << bad << " %\n";
        EXPECT_LT(bad, bound) << term << " " << b.scene << (right == &altered ? " altered" : "");
      }
    }
  }
}

// The rank transform counts the darker pixels of the window; the ZNCC term is 0 for a window
// against an affine copy of itself, 32 against a flat one and the same as its definition elsewhere.
TEST(DataTerms, RankAndZnccFollowTheirDefinitions) {
  using visionpipe::stereo::DataTerm;
  using visionpipe::stereo::MatchingCost;
  cv::Mat dot(9, 9, CV_8UC1, cv::Scalar(100));
  dot.at<unsigned char>(4, 4) = 200;
  dot.at<unsigned char>(3, 3) = 250;
  std::vector<std::uint8_t> ranks;
  visionpipe::stereo::rank_transform(dot, 3, ranks);
  EXPECT_EQ(ranks[4 * 9 + 4], 7);   // 7 of its 8 neighbours are darker (100), one brighter (250)
  EXPECT_EQ(ranks[3 * 9 + 3], 8);
  EXPECT_EQ(ranks[0], 0);           // flat: nothing darker
  visionpipe::stereo::rank_transform(dot, 5, ranks);
  EXPECT_EQ(ranks[4 * 9 + 4], 23);
  EXPECT_THROW(visionpipe::stereo::rank_transform(dot, 4, ranks), visionpipe::Error);
  EXPECT_THROW(visionpipe::stereo::rank_transform(dot, 17, ranks), visionpipe::Error);

  const SyntheticPair p = render_planes(cv::Size(64, 48), cv::Rect(20, 12, 24, 20), 3, 9, 8, 2.0);
  cv::Mat affine;
  p.left.convertTo(affine, CV_8U, 0.5, 20);  // 0.5 I + 20: no clipping, rounding only
  MatchingCost cost;
  visionpipe::stereo::DataTermWindows windows;
  windows.zncc = 5;
  cost.prepare(p.left, p.left, DataTerm::kZncc, windows);
  EXPECT_EQ(cost.max_cost(), 64);
  std::vector<std::int16_t> row(64), expected(64);
  cost.row_costs(24, 0, 99, row.data(), 1);
  for (int x = 0; x < 64; ++x) EXPECT_EQ(row[x], 0) << x;
  cost.prepare(p.left, affine, DataTerm::kZncc, windows);
  cost.row_costs(24, 0, 99, row.data(), 1);
  for (int x = 0; x < 64; ++x) EXPECT_LE(row[x], 1) << x;  // rounding of 0.5 I: ZNCC >= 0.985
  // At disparity 3: the definition, computed here on the replicated-border windows.
  cost.prepare(p.left, p.right, DataTerm::kZncc, windows);
  cost.row_costs(24, 3, 99, row.data(), 1);
  const auto at = [](const cv::Mat& m, int x, int y) {
    return double(m.at<unsigned char>(std::clamp(y, 0, m.rows - 1), std::clamp(x, 0, m.cols - 1)));
  };
  for (int x = 0; x < 64; ++x) {
    if (x < 3) {
      EXPECT_EQ(row[x], 99) << x;  // x - 3 outside the right image
      continue;
    }
    double sl = 0, sr = 0, sll = 0, srr = 0, slr = 0;
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) {
        const double l = at(p.left, x + dx, 24 + dy), r = at(p.right, x - 3 + dx, 24 + dy);
        sl += l; sr += r; sll += l * l; srr += r * r; slr += l * r;
      }
    const double n = 25, zncc = (n * slr - sl * sr) / std::sqrt((n * sll - sl * sl) * (n * srr - sr * sr));
    EXPECT_NEAR(row[x], 32 * (1 - zncc), 0.55) << x;
  }
  cost.prepare(p.left, cv::Mat(48, 64, CV_8UC1, cv::Scalar(128)), DataTerm::kZncc, windows);
  cost.row_costs(24, 0, 99, row.data(), 1);
  for (int x = 0; x < 64; ++x) EXPECT_EQ(row[x], 32) << x;  // a flat right view: no correlation
  windows.zncc = 17;
  EXPECT_THROW(cost.prepare(p.left, p.right, DataTerm::kZncc, windows), visionpipe::Error);
  EXPECT_THROW(visionpipe::stereo::data_term_from_name("sad"), visionpipe::Error);
}

}  // namespace
