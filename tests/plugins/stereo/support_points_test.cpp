// stereo.support_points through the one-stage harness (synthetic planes with exact truth, both
// views, a textureless pair, bad parameters and inputs), its triangulated prior directly, and
// stereo.sgm's prior input (unchanged without it, refused when it does not fit, accuracy bounds
// with it on the shared Middlebury pairs).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "../stage_test_support.hpp"
#include "matcher_test_support.hpp"
#include "middlebury_score.hpp"
#include "stereo_test_data.hpp"
#include "support_matcher.hpp"
#include "synthetic_planes.hpp"

namespace {

using namespace vp_test;
using namespace vp_stereo_test;
using visionpipe::Disparity;
using visionpipe::Image;
namespace support = visionpipe::stereo::support;

struct Supported {
  Disparity prior, spread, support;
  visionpipe::Metrics metrics;
};

std::optional<Supported> run_support(const std::string& params, const cv::Mat& left, const cv::Mat& right) {
  ScratchDir dir;
  auto h = make_stage("stage: stereo.support_points\nparams: {" + params + "}\n", dir.path());
  h.push("left", Image{left, "left"});
  h.push("right", Image{right, "right"});
  h.run_frame();
  const auto prior = h.outputs_as<Disparity>("prior");
  const auto spread = h.outputs_as<Disparity>("spread");
  const auto sparse = h.outputs_as<Disparity>("support");
  EXPECT_EQ(prior.size(), 1u);
  EXPECT_EQ(spread.size(), 1u);
  EXPECT_EQ(sparse.size(), 1u);
  if (prior.empty() || spread.empty() || sparse.empty()) return std::nullopt;
  Supported s{*prior[0], *spread[0], *sparse[0], {}};
  s.prior.values = prior[0]->values.clone();
  s.spread.values = spread[0]->values.clone();
  s.support.values = sparse[0]->values.clone();
  h.close();
  s.metrics = h.metrics();
  return s;
}

// stereo.sgm with a prior pushed on its `prior` port (and a spread on `prior_spread`, when given).
std::optional<Matched> match_with_prior(const std::string& params, const cv::Mat& left, const cv::Mat& right,
                                        const Disparity& prior, const Disparity* spread = nullptr) {
  return run_matcher("stereo.sgm", params, left, right, nullptr, &prior, spread);
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

const cv::Size kSize(160, 120);
const cv::Rect kFront(50, 30, 60, 50);

TEST(StereoSupportPoints, SyntheticPlanesGiveCorrectPointsAndAPriorOverTheImage) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 11, 1, /*noise_sigma=*/2.0);
  const auto s = run_support("num_disparities: 16, border_points: edges", p.left, p.right);
  const auto corners = run_support("num_disparities: 16", p.left, p.right);
  ASSERT_TRUE(s && corners);
  EXPECT_EQ(s->prior.camera, "left");
  EXPECT_EQ(s->prior.num_disparities, 16);
  const double kept = s->metrics.values.at("support_points_count");
  std::cout << "[ figures  ] synthetic planes: " << kept << " of " << s->metrics.values.at("candidates_count")
            << " candidates kept, prior bad > 1 px " << bad_percent(s->prior.values, p.left_truth, p.right_truth, -1)
            << " %\n";
  // A 5-px grid over 160x120 has 30 x 22 candidates; random texture fails none of the tests but
  // near the depth edges (left-right, isolation) and the left border (no full range there).
  EXPECT_GT(kept, 400);
  // + the border points, every 5 px along the four edges.
  EXPECT_GT(cv::countNonZero(s->support.values > -1e30f), static_cast<int>(kept) + 2 * (160 + 120) / 5 - 8);
  // Every kept point is on its plane (the tests are there to remove the wrong ones).
  int wrong = 0;
  for (int y = 0; y < kSize.height; ++y)
    for (int x = 0; x < kSize.width; ++x) {
      const float d = s->support.values.at<float>(y, x);
      if (Disparity::is_valid(d) && x > 2 && y > 2 && x < kSize.width - 3 && y < kSize.height - 3)
        wrong += std::abs(d - p.left_truth.at<float>(y, x)) > 1;
    }
  EXPECT_EQ(wrong, 0);
  // With the edges' points the triangles cover the image (with the corners only, cv::Subdiv2D
  // drops slivers along the edges: measured 96 %); planes are exact away from the depth edges
  // (triangles spanning an edge interpolate across it: measured about 8 % of the pixels).
  EXPECT_DOUBLE_EQ(s->metrics.values.at("prior_coverage_pct"), 100.0);
  EXPECT_GT(corners->metrics.values.at("prior_coverage_pct"), 90.0);
  EXPECT_EQ(cv::countNonZero(corners->support.values > -1e30f), static_cast<int>(kept) + 4);
  EXPECT_LT(bad_percent(s->prior.values, p.left_truth, p.right_truth, -1), 15.0);
}

TEST(StereoSupportPoints, RightViewGivesTheRightViewsPrior) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 11, 2, 2.0);
  const auto s = run_support("num_disparities: 16, view: right", p.left, p.right);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->prior.camera, "right");
  EXPECT_LT(bad_percent(s->prior.values, p.right_truth, p.left_truth, +1), 15.0);
}

// A flat pair has no texture anywhere: no point, no prior, and stereo.sgm with that prior is
// stereo.sgm without one (every pixel keeps the full range).
TEST(StereoSupportPoints, ATexturelessPairGivesNoPointsAndAnEmptyPrior) {
  const cv::Mat flat(kSize, CV_8UC1, cv::Scalar(128));
  const auto s = run_support("num_disparities: 16", flat, flat);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->metrics.values.at("support_points_count"), 0);
  EXPECT_EQ(s->metrics.values.at("textureless_count"), s->metrics.values.at("candidates_count"));
  EXPECT_EQ(s->metrics.values.at("prior_coverage_pct"), 0);
  EXPECT_EQ(cv::countNonZero(s->prior.values > -1e30f), 0);
  const SyntheticPair p = render_planes(kSize, kFront, 3, 11, 3, 2.0);
  const auto plain = run_matcher("stereo.sgm", "num_disparities: 16", p.left, p.right);
  const auto with_empty = match_with_prior("num_disparities: 16", p.left, p.right, s->prior);
  ASSERT_TRUE(plain && with_empty);
  EXPECT_TRUE(identical(plain->disparity.values, with_empty->disparity.values));
}

TEST(StereoSupportPoints, BadParametersAreRefusedNamingTheKey) {
  expect_refused("stereo.support_points", {
      {"num_disparities: 1", "num_disparities", ""},
      {"grid_step: 0", "grid_step", ""},
      {"census_window: 4", "census_window", "odd"},
      {"census_window: 9", "census_window", ""},
      {"match_window: 6", "match_window", "odd"},
      {"match_window: 17", "match_window", ""},
      {"min_texture: -1", "min_texture", ""},
      {"uniqueness_ratio: 100", "uniqueness_ratio", ""},
      {"max_lr_difference: -1", "max_lr_difference", ""},
      {"neighbourhood: 0", "neighbourhood", ""},
      {"min_neighbours: -1", "min_neighbours", ""},
      {"border_points: all", "border_points", "corners"},
      {"view: middle", "view", ""},
      {"grid_stp: 3", "grid_step", "did you mean"},
  });
}

TEST(StereoSupportPoints, InputErrorsNameTheFrame) {
  expect_pair_errors_name_the_frame(
      [](const std::string& params, const cv::Mat& l, const cv::Mat& r) { run_support(params, l, r); });
}

// The prior of three points is their plane inside their triangle and nothing outside it.
TEST(StereoSupportPoints, TheTriangulatedPriorIsThePlaneOfEachTriangle) {
  const cv::Size size(40, 30);
  // d = 2 + 0.25 x + 0.1 y at the three points.
  const auto plane = [](int x, int y) { return 2.0f + 0.25f * x + 0.1f * y; };
  const std::vector<support::SupportPoint> points = {{0, 0, plane(0, 0)}, {39, 0, plane(39, 0)}, {0, 29, plane(0, 29)}};
  cv::Mat prior;
  support::triangulated_prior(points, size, prior);
  int inside = 0;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const float d = prior.at<float>(y, x);
      const bool in_triangle = x / 39.0 + y / 29.0 <= 1.0 - 1e-6;
      if (in_triangle) {
        ++inside;
        EXPECT_NEAR(d, plane(x, y), 1e-3) << x << "," << y;
      } else if (x / 39.0 + y / 29.0 > 1.0 + 1e-6) {
        EXPECT_FALSE(Disparity::is_valid(d)) << x << "," << y;
      }
    }
  EXPECT_GT(inside, 500);
  // Fewer than three points: no triangle, no prior.
  support::triangulated_prior({points[0], points[1]}, size, prior);
  EXPECT_EQ(cv::countNonZero(prior > -1e30f), 0);
  EXPECT_THROW(support::triangulated_prior({{0, 0, 1}, {40, 0, 1}, {0, 29, 1}}, size, prior), visionpipe::Error);
}

// --- stereo.sgm's prior input ------------------------------------------------------------------

TEST(StereoSgmPrior, APriorWithoutPenaltyChangesNothingAndAGoodOneKeepsThePlanes) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 11, 4, 2.0);
  const auto s = run_support("num_disparities: 16", p.left, p.right);
  const auto plain = run_matcher("stereo.sgm", "num_disparities: 16", p.left, p.right);
  const auto ignored = match_with_prior("num_disparities: 16, prior_penalty: 0", p.left, p.right, s->prior);
  const auto narrowed = match_with_prior("num_disparities: 16, prior_penalty: 24", p.left, p.right, s->prior, &s->spread);
  ASSERT_TRUE(s && plain && ignored && narrowed);
  EXPECT_TRUE(identical(plain->disparity.values, ignored->disparity.values));
  EXPECT_FALSE(identical(plain->disparity.values, narrowed->disparity.values));
  const double plain_bad = bad_percent(plain->disparity.values, p.left_truth, p.right_truth, -1);
  const double narrowed_bad = bad_percent(narrowed->disparity.values, p.left_truth, p.right_truth, -1);
  std::cout << "[ figures  ] synthetic planes: stereo.sgm " << plain_bad << " %, with the prior " << narrowed_bad
            << " % bad > 1 px\n";
  // The prior is wrong only in the triangles across the depth edges, and there the spread keeps
  // both depths inside the band. Room of 1 point.
  EXPECT_LT(narrowed_bad, plain_bad + 1.0);
}

// A prior that says 0 px everywhere, with a penalty larger than any census cost, drags every pixel
// of the 11-px plane off it: the prior does reach the cost volume (and pixels where it is invalid
// do not follow it).
TEST(StereoSgmPrior, AWrongPriorWithALargePenaltyIsFollowedWhereItIsValid) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 11, 5, 2.0);
  Disparity prior;
  prior.values = cv::Mat(kSize, CV_32FC1, cv::Scalar(0.0f));
  prior.values.colRange(0, kSize.width / 2).setTo(Disparity::kInvalid);
  prior.camera = "left";
  const auto m = match_with_prior("num_disparities: 16, prior_radius: 1, prior_penalty: 500", p.left, p.right, prior);
  ASSERT_TRUE(m);
  const cv::Rect invalid_half(0, 0, kSize.width / 2, kSize.height), valid_half(kSize.width / 2 + 8, 0,
                                                                                kSize.width / 2 - 8, kSize.height);
  const double followed = bad_percent(m->disparity.values(valid_half), p.left_truth(valid_half),
                                      p.right_truth(valid_half), -1);
  const double untouched = bad_percent(m->disparity.values(invalid_half), p.left_truth(invalid_half),
                                       p.right_truth(invalid_half), -1);
  EXPECT_GT(followed, 90.0);
  EXPECT_LT(untouched, 10.0);
}

TEST(StereoSgmPrior, APriorThatDoesNotFitIsAnErrorNamingTheFrame) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 11, 6);
  Disparity small;
  small.values = cv::Mat(cv::Size(80, 60), CV_32FC1, cv::Scalar(3.0f));
  small.camera = "left";
  std::string message = error_of([&] { match_with_prior("num_disparities: 16", p.left, p.right, small); });
  EXPECT_NE(message.find("frame 0"), std::string::npos) << message;
  EXPECT_NE(message.find("80x60"), std::string::npos) << message;
  Disparity other;
  other.values = cv::Mat(kSize, CV_32FC1, cv::Scalar(3.0f));
  other.camera = "right";
  message = error_of([&] { match_with_prior("num_disparities: 16", p.left, p.right, other); });
  EXPECT_NE(message.find("frame 0"), std::string::npos) << message;
  EXPECT_NE(message.find("camera 'right'"), std::string::npos) << message;
  expect_refused("stereo.sgm", {{"prior_radius: -1", "prior_radius", ""}, {"prior_penalty: 901", "prior_penalty", ""}});
}

// --- real data ---------------------------------------------------------------------------------

// On the six shared pairs at native size, grey: the support points are right (what the
// uniqueness, left-right and isolation tests are for), and stereo.sgm with their prior at its
// defaults (prior_radius 6, prior_penalty 8, the spread) stays within its measured figures.
// Measured: 2088, 3042, 4073, 2133, 4390, 3122 support points, of which 97.4, 98.8, 97.2, 99.4,
// 97.9, 95.1 % are within 1 px of the ground truth (those on a scored pixel; bounds about a point
// lower); stereo.sgm without -> with the prior 4.33 -> 4.02, 0.85 ->
// 0.84, 0.91 -> 1.05, 0.20 -> 0.20, 3.31 -> 3.29, 5.95 -> 6.04 % (pipelines/measurement/sgm-prior.yaml
// has the table). Bounds: the figure plus about 1 point (deterministic stages: room for a change of
// rounding, not for a real loss), each below ELAS's (5.28, 4.60, 3.12, 4.32, 7.07, 11.27 %).
TEST(StereoSgmPrior, MiddleburyAccuracyBounds) {
  VP_REQUIRE_SHARED_DATA();
  struct Bound {
    std::string scene, mask;
    double max_bad_pct, min_right_points_pct;
  };
  const Bound bounds[] = {
      {"tsukuba", "nonocc.png", 5.0, 96.25}, {"venus", "nonocc.png", 1.75, 97.75},
      {"sawtooth", "nonocc-lr.png", 2.0, 96.25}, {"map", "nonocc-lr.png", 0.75, 98.5},
      {"cones", "nonocc.png", 4.25, 97.0},     {"teddy", "nonocc.png", 7.0, 94.0},
  };
  for (const auto& b : bounds) {
    const MiddleburyScene& scene = middlebury_scene(b.scene);
    const auto [left, right] = read_pair(scene);
    const std::string range = "num_disparities: " + std::to_string(scene.num_disparities);
    const auto s = run_support(range, left, right);
    ASSERT_TRUE(s);
    const auto m = match_with_prior(range, left, right, s->prior, &s->spread);
    ASSERT_TRUE(m);
    const Score with_prior = score(scene, m->disparity.values, b.mask);
    // The support points: the share of those on a scored pixel that are within 1 px (the sparse
    // map scored, its invalid pixels aside).
    const Score points = score(scene, s->support.values, b.mask);
    const double right_points = 100.0 - points.bad_of_valid_pct;
    std::cout << "[ figures  ] stereo.sgm + prior " << b.scene << " " << b.mask << ": bad>1px " << with_prior.bad_pct
              << " %; " << s->metrics.values.at("support_points_count") << " support points, " << right_points
              << " % within 1 px\n";
    EXPECT_LT(with_prior.bad_pct, b.max_bad_pct) << b.scene;
    EXPECT_GT(right_points, b.min_right_points_pct) << b.scene;
  }
}

// Tsukuba with the right view's gain, gamma and black level changed (as sgm_test's altered pair):
// the census support points keep the prior, and the matcher, where they were. Measured 4.28 %
// (4.63 % without the prior); 1 point of room.
TEST(StereoSgmPrior, TsukubaWithAnAlteredRightViewStaysAccurate) {
  VP_REQUIRE_SHARED_DATA();
  const MiddleburyScene& scene = middlebury_scene("tsukuba");
  const auto [left, right] = read_pair(scene);
  const cv::Mat altered = radiometrically_altered(right, 1.3, 0.8, 4);
  const auto s = run_support("num_disparities: 16", left, altered);
  ASSERT_TRUE(s);
  const auto m = match_with_prior("num_disparities: 16", left, altered, s->prior, &s->spread);
  ASSERT_TRUE(m);
  const double bad = score(scene, m->disparity.values, "nonocc.png").bad_pct;
  std::cout << "[ figures  ] stereo.sgm + prior, tsukuba right view altered: " << bad << " % bad > 1 px\n";
  EXPECT_LT(bad, 5.25);
}

}  // namespace
