// The gradient term of the shared data terms (data_terms.hpp: gradient_weight,
// gradient_truncation) in stereo.sgm and stereo.gc: the costs follow the formula, weight 0 leaves
// the maps as they were, the map is the same at any thread count, bad parameters are refused
// naming the key, and measured bounds on real pairs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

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
using visionpipe::stereo::DataTerm;
using visionpipe::stereo::DataTermWindows;
using visionpipe::stereo::GradientTerm;
using visionpipe::stereo::MatchingCost;

bool same_map(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

// (I(x + 1) - I(x - 1)) / 2, replicated border: the derivative data_terms.hpp defines.
double derivative(const cv::Mat& gray, int x, int y) {
  const auto at = [&](int c) { return double(gray.at<unsigned char>(y, std::clamp(c, 0, gray.cols - 1))); };
  return (at(x + 1) - at(x - 1)) / 2;
}

// For every term, the cost with the gradient term minus the cost without it is
// round(weight * min(|dL - dR|, truncation)) in the term's unit (half grey levels for bt, whose
// raw costs are in half grey levels); outside the right image both give `outside`.
TEST(GradientTerm, CostsFollowTheFormula) {
  const SyntheticPair p = render_planes(cv::Size(64, 48), cv::Rect(20, 12, 24, 20), 3, 9, 8, 4.0);
  const cv::Mat right = radiometrically_altered(p.right, 1.2, 1.0, 6);  // the derivatives differ by a gain
  const GradientTerm gradient{0.75, 10};
  std::vector<std::int16_t> plain(64), with(64);
  for (const DataTerm term : {DataTerm::kBirchfieldTomasi, DataTerm::kCensus, DataTerm::kRank, DataTerm::kZncc}) {
    MatchingCost base, graded;
    base.prepare(p.left, right, term, DataTermWindows{});
    graded.prepare(p.left, right, term, DataTermWindows{}, gradient);
    const int unit = term == DataTerm::kBirchfieldTomasi ? 2 : 1;
    EXPECT_EQ(graded.max_cost(), base.max_cost() + std::lround(unit * 0.75 * 10)) << "in the term's unit";
    int changed = 0, saturated = 0;
    for (const int y : {5, 24, 40})
      for (const int d : {0, 3, 7}) {
        base.row_costs(y, d, 999, plain.data(), 1);
        graded.row_costs(y, d, 999, with.data(), 1);
        for (int x = 0; x < 64; ++x) {
          if (x < d) {
            EXPECT_EQ(with[x], 999);
            continue;
          }
          const double difference = std::abs(derivative(p.left, x, y) - derivative(right, x - d, y));
          const long expected = std::lround(unit * gradient.weight * std::min(difference, 10.0));
          EXPECT_EQ(with[x] - plain[x], expected) << int(term) << " x " << x << " y " << y << " d " << d;
          changed += expected > 0;
          saturated += difference >= 10;
        }
      }
    // The pair is textured: the term acts on most pixels and its truncation on some.
    EXPECT_GT(changed, 200);
    EXPECT_GT(saturated, 10);
  }
  // BGR: the derivative is read from the grey conversion, as census's.
  cv::Mat left_bgr, right_bgr, left_gray, right_gray;
  cv::cvtColor(p.left, left_bgr, cv::COLOR_GRAY2BGR);
  cv::cvtColor(right, right_bgr, cv::COLOR_GRAY2BGR);
  MatchingCost bgr, gray;
  bgr.prepare(left_bgr, right_bgr, DataTerm::kCensus, DataTermWindows{}, gradient);
  gray.prepare(p.left, right, DataTerm::kCensus, DataTermWindows{}, gradient);
  bgr.row_costs(24, 3, 999, plain.data(), 1);
  gray.row_costs(24, 3, 999, with.data(), 1);
  EXPECT_EQ(plain, with);
  // Out of range: refused.
  MatchingCost refused;
  EXPECT_THROW(refused.prepare(p.left, right, DataTerm::kCensus, DataTermWindows{}, GradientTerm{-1, 10}),
               visionpipe::Error);
  EXPECT_THROW(refused.prepare(p.left, right, DataTerm::kCensus, DataTermWindows{}, GradientTerm{16, 20}),
               visionpipe::Error);
  EXPECT_THROW(refused.prepare(p.left, right, DataTerm::kCensus, DataTermWindows{}, GradientTerm{1, 0}),
               visionpipe::Error);
}

std::optional<Matched> match(const std::string& stage, const std::string& params, const cv::Mat& left,
                             const cv::Mat& right) {
  return run_matcher(stage, params, left, right);
}

// Weight 0 is the matcher as it was: the map at the defaults equals the one with gradient_weight 0
// (whatever the truncation) and the one with a weight so small that every added cost rounds to 0
// (0.01 * 16 = 0.16), which runs the term's code path: the term adds nothing but its costs.
// A weight that does add costs changes the map.
TEST(GradientTerm, WeightZeroGivesTheFormerMapInBothMatchers) {
  const SyntheticPair p = render_planes(cv::Size(128, 96), cv::Rect(40, 24, 48, 40), 3, 9, 5, 4.0);
  const cv::Mat altered = radiometrically_altered(p.right, 1.3, 0.8, 4);
  for (const char* stage : {"stereo.sgm", "stereo.gc"})
    for (const char* term : {"census", "bt"}) {
      const std::string base = std::string("num_disparities: 16, data_term: ") + term;
      const auto former = match(stage, base, p.left, altered);
      const auto zero = match(stage, base + ", gradient_weight: 0, gradient_truncation: 200", p.left, altered);
      const auto tiny = match(stage, base + ", gradient_weight: 0.01", p.left, altered);
      const auto weighted = match(stage, base + ", gradient_weight: 2, gradient_truncation: 30", p.left, altered);
      ASSERT_TRUE(former && zero && tiny && weighted);
      EXPECT_TRUE(same_map(former->disparity.values, zero->disparity.values)) << stage << " " << term;
      EXPECT_TRUE(same_map(former->disparity.values, tiny->disparity.values)) << stage << " " << term;
      EXPECT_FALSE(same_map(former->disparity.values, weighted->disparity.values)) << stage << " " << term;
    }
}

TEST(GradientTerm, MapsDoNotDependOnTheNumberOfThreads) {
  const SyntheticPair p = render_planes(cv::Size(200, 150), cv::Rect(60, 40, 70, 60), 4, 13, 7, 4.0);
  const int threads = cv::getNumThreads();
  for (const char* stage : {"stereo.sgm", "stereo.gc"}) {
    std::optional<Matched> reference;
    for (const int n : {4, 2, 1}) {  // 1 last: TBB keeps the smallest limit asked for
      cv::setNumThreads(n);
      const auto m = match(stage, "num_disparities: 24, gradient_weight: 1, gradient_truncation: 12", p.left, p.right);
      ASSERT_TRUE(m);
      if (!reference) reference = m;
      EXPECT_TRUE(same_map(m->disparity.values, reference->disparity.values)) << stage << " " << n << " threads";
    }
  }
  cv::setNumThreads(threads);
}

TEST(GradientTerm, BadParametersAreRefusedNamingTheKey) {
  for (const char* stage : {"stereo.sgm", "stereo.gc"})
    expect_refused(stage, {
        {"gradient_weight: -0.5", "gradient_weight", ""},
        {"gradient_weight: 17", "gradient_weight", ""},
        {"gradient_weight: heavy", "gradient_weight", ""},
        {"gradient_truncation: 0", "gradient_truncation", ""},
        {"gradient_truncation: 256", "gradient_truncation", ""},
        {"gradient_weight: 16, gradient_truncation: 20", "gradient_weight", "at most 255"},
        {"gradient_wieght: 1", "gradient_weight", "did you mean"},
    });
}

// --- real data ---------------------------------------------------------------------------------

struct PairBounds {
  const char* scene;
  double plain_max_pct, altered_max_pct;
};

// `stage` with `gradient` on each pair, plain and with the right view altered: nonocc bad > 1 px
// below the pair's bound.
void expect_bounds(const char* stage, const std::string& gradient, const std::vector<PairBounds>& bounds) {
  for (const auto& b : bounds) {
    const MiddleburyScene& scene = middlebury_scene(b.scene);
    const ScenePair pair = read_pair(scene);
    const cv::Mat altered = radiometrically_altered(pair.right, 1.3, 0.8, 4);
    const std::string params = "num_disparities: " + std::to_string(scene.num_disparities) + ", " + gradient;
    for (const cv::Mat* right : {&pair.right, &altered}) {
      const auto m = match(stage, params, pair.left, *right);
      ASSERT_TRUE(m);
      const double bad = score(scene, m->disparity.values, "nonocc.png").bad_pct;
      std::cout << "[ figures  ] " << stage << " " << gradient << " " << b.scene << (right == &altered ? " altered" : "")
                << ": bad>1px " << bad << " %\n";
      EXPECT_LT(bad, right == &altered ? b.altered_max_pct : b.plain_max_pct) << stage << " " << b.scene;
    }
  }
}

// The gradient term on the six shared pairs at native size, grey, nonocc bad > 1 px (nonocc-lr for
// sawtooth and map), invalid counted as bad, plain / right view altered (gain 1.3, gamma 0.8,
// black level 4). stereo.sgm at its defaults: 4.38/4.56, 0.80/0.81, 0.82/0.83, 0.23/0.31,
// 3.26/3.35, 5.81/7.78 %; with gradient_weight 1, gradient_truncation 4 (sgm-gradient.yaml):
// 3.98/4.10, 0.84/0.83, 0.90/0.88, 0.24/0.28, 3.18/3.24, 5.59/7.40 %: it wins tsukuba, cones and
// teddy and loses venus, sawtooth and plain map by 0.01-0.08 points (every setting of
// sgm-gradient.yaml's sweep loses venus and sawtooth), so it is not the default.
// The bounds sit between the measured figure and the default's (the matcher is deterministic, a
// change of rounding moves a figure by hundredths): a term that stopped helping fails them.
TEST(GradientTerm, SgmOnTsukubaAndTeddy) {
  VP_REQUIRE_SHARED_DATA();
  expect_bounds("stereo.sgm", "gradient_weight: 1, gradient_truncation: 4", {{"tsukuba", 4.25, 4.35}, {"teddy", 5.75, 7.65}});
}

// stereo.gc (defaults: truncated linear, lambda 7, the band: 2.21/2.21, 0.26/0.26, 1.24/1.24,
// 0.34/0.36, 3.49/3.51, 8.07/9.75 % plain/altered) with gradient_weight 0.125, gradient_truncation 8
// (gc-gradient.yaml, which has the sweep made with the Potts defaults before): 1.99/2.05,
// 0.20/0.20, 1.24/1.18, 0.28/0.36, 3.57/3.58, 8.22/9.52 %: it wins tsukuba, venus and map, loses
// cones and plain teddy, so it is off by default. Bounds: the figures plus a few tenths (tsukuba
// stays under issue 5's 2.5 %, teddy under the Potts defaults' 9.45 / 11.05 %).
TEST(GradientTerm, GcOnTsukubaAndTeddy) {
  VP_REQUIRE_SHARED_DATA();
  expect_bounds("stereo.gc", "gradient_weight: 0.125, gradient_truncation: 8", {{"tsukuba", 2.5, 2.5}, {"teddy", 9.4, 10.9}});
}

}  // namespace
