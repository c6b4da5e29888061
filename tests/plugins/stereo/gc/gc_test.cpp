// stereo.gc: the graph-cut matcher through the one-stage harness (synthetic pairs with known
// disparity, both views, ROI, parameter and input errors, determinism, Tsukuba accuracy) and its
// library directly (the energy over the moves, cancellation, both max-flow solvers against a
// brute-force minimum cut).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <optional>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/geometry_types.hpp>

#include "../../stage_test_support.hpp"
#include "../../stereo/stereo_test_data.hpp"
#include "../../stereo/matcher_test_support.hpp"
#include "../../stereo/middlebury_score.hpp"
#include "../../stereo/synthetic_planes.hpp"
#include "gc_matcher.hpp"
#include "gc_maxflow.hpp"

namespace {

using namespace vp_test;
using namespace vp_stereo_test;
using visionpipe::Disparity;
using visionpipe::Image;
namespace gc = visionpipe::stereo::gc;

// One frame through stereo.gc; a copy of its disparity (the packet belongs to the plugin).
std::optional<Disparity> match(const std::string& params, const cv::Mat& left, const cv::Mat& right,
                               const visionpipe::Roi* roi = nullptr,
                               visionpipe::Metrics* metrics = nullptr) {
  ScratchDir dir;
  auto h = make_stage("stage: stereo.gc\nparams: {" + params + "}\n", dir.path());
  h.push("left", Image{left, "left"});
  h.push("right", Image{right, "right"});
  if (roi) h.push("roi", *roi);
  h.run_frame();
  auto out = h.outputs_as<Disparity>("disparity");
  EXPECT_EQ(out.size(), 1u);
  h.close();
  if (metrics) *metrics = h.metrics();
  if (out.empty()) return std::nullopt;
  Disparity copy = *out[0];
  copy.values = out[0]->values.clone();
  return copy;
}

const cv::Size kSize(128, 96);

// The tests below set cv::setNumThreads (as the executor does from --threads); this puts the
// previous count back.
struct OpenCvThreadsRestored {
  int previous = cv::getNumThreads();
  ~OpenCvThreadsRestored() { cv::setNumThreads(previous); }
};
const cv::Rect kFront(40, 24, 48, 40);

TEST(GraphCut, SyntheticPlanesAreRecoveredAlmostExactly) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 9, 1);
  visionpipe::Metrics metrics;
  const auto d = match("num_disparities: 16", p.left, p.right, nullptr, &metrics);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->min_disparity, 0);
  EXPECT_EQ(d->num_disparities, 16);
  EXPECT_EQ(d->camera, "left");
  const double bad = bad_percent(d->values, p.left_truth, p.right_truth, -1);
  // Two planes of random texture, no noise: only pixels next to the occluded strips may be off
  // (measured 0 %); 0.5 % leaves room for a pixel-wide band along the occlusion edges.
  EXPECT_LT(bad, 0.5);
  std::cout << "[ figures  ] synthetic planes: " << bad << " % bad > 1 px; energy "
            << metrics.values.at("gc_energy_initial") << " -> " << metrics.values.at("gc_energy_final") << " in "
            << metrics.values.at("gc_iterations") << " cycles\n";
  EXPECT_EQ(metrics.values.at("frames_count"), 1);
  EXPECT_GE(metrics.values.at("gc_iterations"), 1);
  EXPECT_EQ(metrics.values.at("gc_moves_count") + metrics.values.at("gc_moves_skipped_count"),
            16 * metrics.values.at("gc_iterations"));
  EXPECT_LT(metrics.values.at("gc_energy_final"), metrics.values.at("gc_energy_initial"));
  EXPECT_GT(metrics.values.at("gc_memory_bytes"), 2.0 * 16 * kSize.area());
  // Columns x < min_disparity have nothing to match: here none (min 0), so every pixel is valid.
  EXPECT_EQ(cv::countNonZero(d->values == Disparity::kInvalid), 0);
}

TEST(GraphCut, NoisySyntheticPairStaysAccurateAndBgrWorks) {
  const SyntheticPair p = render_planes(kSize, kFront, 2, 7, 2, /*noise_sigma=*/4.0);
  const auto gray = match("num_disparities: 12", p.left, p.right);
  ASSERT_TRUE(gray);
  // Noise of sigma 4 grey levels on both views; winner-take-all alone is off on several % here,
  // the smoothness term pulls it back under 2 % (measured about 0.3 %).
  EXPECT_LT(bad_percent(gray->values, p.left_truth, p.right_truth, -1), 2.0);
  cv::Mat left_bgr, right_bgr;
  cv::cvtColor(p.left, left_bgr, cv::COLOR_GRAY2BGR);
  cv::cvtColor(p.right, right_bgr, cv::COLOR_GRAY2BGR);
  const auto bgr = match("num_disparities: 12", left_bgr, right_bgr);
  ASSERT_TRUE(bgr);
  // Three equal channels: the mean over channels equals the gray cost, so the map is the same.
  EXPECT_EQ(cv::countNonZero(bgr->values != gray->values), 0);
}

// The census (and rank) data term compares the order of intensities in a window, ZNCC their
// deviations from the window's mean, so another gain, gamma and black level of the right view
// barely changes them; Birchfield–Tomasi compares raw intensities.
TEST(GraphCut, CensusRankAndZnccAreRobustToARadiometricChangeOfTheRightView) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 9, 11, /*noise_sigma=*/2.0);
  const cv::Mat altered = radiometrically_altered(p.right, 1.3, 0.8, 4);
  const auto census = match("num_disparities: 16, data_term: census", p.left, altered);
  const auto bt = match("num_disparities: 16, data_term: bt", p.left, altered);
  ASSERT_TRUE(census && bt);
  const double census_bad = bad_percent(census->values, p.left_truth, p.right_truth, -1);
  const double bt_bad = bad_percent(bt->values, p.left_truth, p.right_truth, -1);
  std::cout << "[ figures  ] stereo.gc, right view gain 1.3, gamma 0.8, +4: census " << census_bad << " %, bt "
            << bt_bad << " % bad > 1 px\n";
  // Measured: census 0.29 %, bt 87.6 % (most costs hit data_truncation, the smoothness decides).
  EXPECT_LT(census_bad, 1.0);
  EXPECT_GT(bt_bad, 30.0);
  // Rank and ZNCC are invariant to the same change (monotonic; affine within a window).
  for (const char* term : {"rank", "zncc"}) {
    const auto m = match(std::string("num_disparities: 16, data_term: ") + term, p.left, altered);
    ASSERT_TRUE(m);
    const double bad = bad_percent(m->values, p.left_truth, p.right_truth, -1);
    std::cout << "[ figures  ] stereo.gc, right view altered, " << term << ": " << bad << " % bad > 1 px\n";
    EXPECT_LT(bad, 1.5) << term;  // measured: rank 0.25 %, zncc 0.57 %
  }
}

TEST(GraphCut, RightViewMatchesTheRightTruth) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 9, 3);
  const auto d = match("num_disparities: 16, view: right", p.left, p.right);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->camera, "right");
  EXPECT_LT(bad_percent(d->values, p.right_truth, p.left_truth, +1), 0.5);
}

TEST(GraphCut, NonZeroMinDisparityAndUnmatchableColumns) {
  const SyntheticPair p = render_planes(kSize, kFront, 6, 11, 4);
  const auto d = match("num_disparities: 8, min_disparity: 5", p.left, p.right);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->min_disparity, 5);
  EXPECT_LT(bad_percent(d->values, p.left_truth, p.right_truth, -1), 1.0);
  // Columns 0..4 have no candidate inside the right image (x - 5 < 0): invalid; all others valid.
  EXPECT_EQ(cv::countNonZero(d->values.colRange(0, 5) != Disparity::kInvalid), 0);
  EXPECT_EQ(cv::countNonZero(d->values.colRange(5, kSize.width) == Disparity::kInvalid), 0);
}

TEST(GraphCut, RoiIsMatchedAndTheRestIsInvalid) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 9, 5);
  const visionpipe::Roi roi{cv::Rect(50, 30, 40, 30), "left"};
  const auto d = match("num_disparities: 16", p.left, p.right, &roi);
  ASSERT_TRUE(d);
  cv::Mat outside = cv::Mat::ones(kSize, CV_8UC1);
  outside(roi.rect).setTo(0);
  EXPECT_EQ(cv::countNonZero((d->values != Disparity::kInvalid) & outside), 0);
  const cv::Mat inside = d->values(roi.rect);
  EXPECT_EQ(cv::countNonZero(inside == Disparity::kInvalid), 0);
  // Inside the ROI the truth is recovered as in a full-image match.
  int bad = 0;
  for (int y = roi.rect.y; y < roi.rect.br().y; ++y)
    for (int x = roi.rect.x; x < roi.rect.br().x; ++x)
      bad += std::abs(d->values.at<float>(y, x) - p.left_truth.at<float>(y, x)) > 1.0f;
  EXPECT_LT(bad, roi.rect.area() / 100) << "ROI pixels off by more than 1 px";
  const visionpipe::Roi empty{cv::Rect(500, 500, 10, 10), "left"};
  const auto none = match("num_disparities: 16", p.left, p.right, &empty);
  ASSERT_TRUE(none);
  EXPECT_EQ(cv::countNonZero(none->values != Disparity::kInvalid), 0);
}

TEST(GraphCut, LeftRightCheckRemovesTheOccludedStrip) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 9, 10);
  visionpipe::Metrics metrics;
  const auto d = match("num_disparities: 16, disp12_max_diff: 0", p.left, p.right, nullptr, &metrics);
  ASSERT_TRUE(d);
  int occluded = 0, occluded_invalid = 0, visible = 0, visible_wrong = 0;
  for (int y = 0; y < kSize.height; ++y)
    for (int x = 16; x < kSize.width; ++x) {  // x >= 16: every candidate inside the right image
      const float truth = p.left_truth.at<float>(y, x), v = d->values.at<float>(y, x);
      const bool seen = p.right_truth.at<float>(y, x - static_cast<int>(truth)) == truth;
      if (seen) {
        ++visible;
        visible_wrong += !Disparity::is_valid(v) || std::abs(v - truth) > 1.0f;
      } else {
        ++occluded;
        occluded_invalid += !Disparity::is_valid(v);
      }
    }
  // The strip the front plane hides in the right view: 6 columns (9 - 3) left of it, 40 rows.
  EXPECT_EQ(occluded, 6 * kFront.height);
  // The smoothness term fills the strip with a wrong disparity; the check must catch most of it
  // (a pixel filled with the background's value next to its true match may pass).
  EXPECT_GE(occluded_invalid * 10, occluded * 8) << occluded_invalid << " of " << occluded;
  EXPECT_LT(visible_wrong * 100, visible) << visible_wrong << " of " << visible << " visible pixels lost or wrong";
  EXPECT_EQ(metrics.values.at("lr_check_invalidated_count"),
            cv::countNonZero(d->values == Disparity::kInvalid));
  // Without the check the strip is filled.
  const auto unchecked = match("num_disparities: 16", p.left, p.right);
  ASSERT_TRUE(unchecked);
  EXPECT_EQ(cv::countNonZero(unchecked->values == Disparity::kInvalid), 0);
}

TEST(GraphCut, TwoRunsAreBitIdentical) {
  const SyntheticPair p = render_planes(kSize, kFront, 2, 7, 6, /*noise_sigma=*/6.0);
  const auto a = match("num_disparities: 12", p.left, p.right);
  const auto b = match("num_disparities: 12", p.left, p.right);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(std::memcmp(a->values.data, b->values.data, a->values.total() * sizeof(float)), 0);
  // The same stage object on a second frame gives the same map too (scratch memory reused).
  ScratchDir dir;
  auto h = make_stage("stage: stereo.gc\nparams: {num_disparities: 12}\n", dir.path());
  for (int frame = 0; frame < 2; ++frame) {
    h.push("left", Image{p.left, "left"});
    h.push("right", Image{p.right, "right"});
    h.run_frame();
  }
  const auto out = h.outputs_as<Disparity>("disparity");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(cv::countNonZero(out[0]->values != a->values), 0);
  EXPECT_EQ(cv::countNonZero(out[1]->values != a->values), 0);
}

// The stage's band: search: support_points (the default) matches ELAS's support points first and
// searches each pixel's band; search: full searches every disparity; a prior input (here the
// truth, as stereo.support_points would give it) replaces the stage's own points. On the planes
// every way is near exact, the band searches far fewer labels, and a bad prior input names the frame.
TEST(GraphCut, TheSearchBandFromSupportPointsOrAPriorInput) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 9, 1);
  visionpipe::Metrics banded_metrics, full_metrics;
  const auto banded = match("num_disparities: 16", p.left, p.right, nullptr, &banded_metrics);
  const auto full = match("num_disparities: 16, search: full", p.left, p.right, nullptr, &full_metrics);
  ASSERT_TRUE(banded && full);
  EXPECT_LT(bad_percent(banded->values, p.left_truth, p.right_truth, -1), 0.5);
  EXPECT_LT(bad_percent(full->values, p.left_truth, p.right_truth, -1), 0.5);
  EXPECT_EQ(full_metrics.values.at("gc_searched_labels"), 16);
  // Two planes, 6 px apart: the band (radius 6 + the triangles' spread) holds fewer than 16 labels.
  EXPECT_LT(banded_metrics.values.at("gc_searched_labels"), 14.0);
  EXPECT_GE(banded_metrics.values.at("gc_searched_labels"), 1.0);

  ScratchDir dir;
  const auto run = [&](const std::string& params, const cv::Mat* prior, const cv::Mat* spread, const std::string& camera,
                       visionpipe::Metrics* metrics) {
    auto h = make_stage("stage: stereo.gc\nparams: {num_disparities: 16, " + params + "}\n", dir.path());
    h.push("left", Image{p.left, "left"});
    h.push("right", Image{p.right, "right"});
    const auto as_disparity = [&](const cv::Mat& values) {
      Disparity d;
      d.values = values;
      d.num_disparities = 16;
      d.camera = camera;
      return d;
    };
    if (prior) h.push("prior", as_disparity(*prior));
    if (spread) h.push("prior_spread", as_disparity(*spread));
    h.run_frame();
    auto out = h.outputs_as<Disparity>("disparity");
    EXPECT_EQ(out.size(), 1u);
    cv::Mat values = out.empty() ? cv::Mat() : out[0]->values.clone();
    h.close();
    if (metrics) *metrics = h.metrics();
    return values;
  };
  visionpipe::Metrics metrics;
  const cv::Mat truth_prior = p.left_truth.clone();
  const cv::Mat from_truth = run("prior_radius: 1", &truth_prior, nullptr, "left", &metrics);
  EXPECT_LT(bad_percent(from_truth, p.left_truth, p.right_truth, -1), 0.5);
  EXPECT_EQ(metrics.values.at("gc_searched_labels"), 3);  // truth +- 1 px, nowhere clamped (3..9 in 0..15)
  const cv::Mat one_px(p.left.size(), CV_32FC1, cv::Scalar(1));
  run("prior_radius: 1", &truth_prior, &one_px, "left", &metrics);
  EXPECT_EQ(metrics.values.at("gc_searched_labels"), 5);
  // The right view's map with the right view's truth as its prior (flipped inside, as the pair).
  const cv::Mat right_prior = p.right_truth.clone();
  const cv::Mat right_map = run("view: right, prior_radius: 1", &right_prior, nullptr, "right", &metrics);
  EXPECT_LT(bad_percent(right_map, p.right_truth, p.left_truth, +1), 0.5);
  EXPECT_EQ(metrics.values.at("gc_searched_labels"), 3);
  // A prior that says every pixel is at 12 +- 1 px: the map can only say 11..13, whatever the data.
  const cv::Mat wrong(p.left.size(), CV_32FC1, cv::Scalar(12));
  const cv::Mat forced = run("prior_radius: 1", &wrong, nullptr, "left", nullptr);
  double lowest = 0, highest = 0;
  cv::minMaxLoc(forced, &lowest, &highest);
  EXPECT_GE(lowest, 11);
  EXPECT_LE(highest, 13);
  // Errors name the frame and what is wrong.
  const cv::Mat small(10, 10, CV_32FC1, cv::Scalar(3));
  std::string message = error_of([&] { run("", &small, nullptr, "left", nullptr); });
  EXPECT_NE(message.find("frame 0"), std::string::npos) << message;
  EXPECT_NE(message.find("10x10"), std::string::npos) << message;
  message = error_of([&] { run("", nullptr, &one_px, "left", nullptr); });
  EXPECT_NE(message.find("prior_spread came without a prior"), std::string::npos) << message;
  message = error_of([&] { run("", &truth_prior, nullptr, "right", nullptr); });
  EXPECT_NE(message.find("camera 'right'"), std::string::npos) << message;
}

TEST(GraphCut, BadParametersAreRefusedNamingTheKey) {
  expect_refused("stereo.gc", {
      {"num_disparities: 0", "num_disparities", ""},
      {"num_disparities: 1", "num_disparities", ""},
      {"num_disparities: 2000", "num_disparities", ""},
      {"min_disparity: 1500", "min_disparity", ""},
      {"lambda: -1", "lambda", ""},
      {"data_truncation: 0", "data_truncation", ""},
      {"edge_factor: 0", "edge_factor", ""},
      {"max_cycles: 0", "max_cycles", ""},
      {"smoothness: linear", "smoothness", ""},
      {"max_flow: fast", "max_flow", ""},
      {"view: middle", "view", ""},
      {"disp12_max_diff: -2", "disp12_max_diff", ""},
      {"lambda: 65535, edge_factor: 64, smoothness: truncated_linear, smoothness_truncation: 1000", "lambda",
       "16777216"},
      {"lamda: 10", "lambda", "did you mean"},
      {"data_term: sad", "data_term", ""},
      {"census_window: 4", "census_window", "odd"},
      {"census_window: 9", "census_window", ""},
      {"census_weight: 0", "census_weight", ""},
      {"data_term: ncc", "data_term", "zncc"},
      {"rank_window: 2", "rank_window", ""},
      {"rank_window: 8", "rank_window", "odd"},
      {"zncc_window: 16", "zncc_window", ""},
      {"rank_weight: 0", "rank_weight", ""},
      {"zncc_weight: 256", "zncc_weight", ""},
      {"edge_threshold: -2", "edge_threshold", ""},
      {"edge_scale: 0", "edge_scale", ""},
      {"smoothness_width: -1", "smoothness_width", ""},
      {"search: coarse_to_fine", "search", "support_points"},
      {"prior_radius: -1", "prior_radius", ""},
  });
  // The same huge lambda is fine with Potts (no truncation factor).
  ScratchDir dir;
  EXPECT_NO_THROW(make_stage("stage: stereo.gc\nparams: {lambda: 65535, edge_factor: 64}\n", dir.path()));
}

TEST(GraphCut, InputErrorsNameTheFrame) {
  const cv::Mat a(40, 60, CV_8UC1, cv::Scalar(1)), b(40, 62, CV_8UC1, cv::Scalar(1));
  ScratchDir dir;
  auto run = [&](const std::string& params, const cv::Mat& l, const cv::Mat& r, const visionpipe::Roi* roi) {
    auto h = make_stage("stage: stereo.gc\nparams: {" + params + "}\n", dir.path());
    h.push("left", Image{l, "left"});
    h.push("right", Image{r, "right"});
    if (roi) h.push("roi", *roi);
    h.run_frame();
  };
  std::string message = error_of([&] { run("", a, b, nullptr); });
  EXPECT_NE(message.find("frame 0"), std::string::npos) << message;
  EXPECT_NE(message.find("62x40"), std::string::npos) << message;
  const cv::Mat deep(40, 60, CV_16UC1, cv::Scalar(1));
  message = error_of([&] { run("", deep, deep, nullptr); });
  EXPECT_NE(message.find("8-bit"), std::string::npos) << message;
  const visionpipe::Roi roi{cv::Rect(5, 5, 10, 10), "left"};
  message = error_of([&] { run("view: right", a, a, &roi); });
  EXPECT_NE(message.find("view: left"), std::string::npos) << message;
  const visionpipe::Roi other{cv::Rect(5, 5, 10, 10), "right"};
  message = error_of([&] { run("", a, a, &other); });
  EXPECT_NE(message.find("camera 'right'"), std::string::npos) << message;
}

// A stop request (Ctrl-C in a run) is seen before the first move: the frame emits nothing, and
// the next frame after the request does the same, instead of a half-optimised disparity map.
TEST(GraphCut, StopRequestEmitsNoDisparity) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 9, 1);
  ScratchDir dir;
  auto h = make_stage("stage: stereo.gc\nparams: {num_disparities: 16}\n", dir.path());
  h.push("left", Image{p.left, "left"});
  h.push("right", Image{p.right, "right"});
  h.run_frame();
  ASSERT_EQ(h.outputs_as<Disparity>("disparity").size(), 1u);  // not stopped: one map
  h.request_stop();
  h.push("left", Image{p.left, "left"});
  h.push("right", Image{p.right, "right"});
  h.run_frame();
  EXPECT_EQ(h.outputs_as<Disparity>("disparity").size(), 1u);  // stopped: nothing more
  h.close();
}

// --- the library directly ----------------------------------------------------------------------

TEST(GraphCutEnergy, DecreasesMonotonicallyOverTheMovesAndMatchesItsDefinition) {
  const SyntheticPair p = render_planes(kSize, kFront, 2, 7, 7, /*noise_sigma=*/8.0);
  for (const gc::Smoothness smoothness : {gc::Smoothness::kPotts, gc::Smoothness::kTruncatedLinear}) {
    gc::GcOptions o;
    o.num_disparities = 12;
    o.smoothness = smoothness;
    o.lambda = 14;  // the figures below were measured at 14 for both kinds
    o.max_cycles = 5;
    gc::GcMatcher m;
    const gc::GcResult r = m.match(p.left, p.right, o);
    ASSERT_EQ(r.energy_per_move.size(), static_cast<std::size_t>(r.moves));
    ASSERT_GE(r.moves, 12);
    // Every cycle visits every label: run, or skipped because it would change nothing.
    EXPECT_EQ(r.moves + r.moves_skipped, r.cycles * o.num_disparities);
    std::cout << "[ figures  ] " << (smoothness == gc::Smoothness::kPotts ? "Potts" : "truncated linear")
              << ": energy " << r.initial_energy << " -> " << r.final_energy() << ", " << r.cycles << " cycles, "
              << r.moves << " moves run, " << r.moves_skipped << " skipped\n";
    double previous = r.initial_energy;
    for (std::size_t i = 0; i < r.energy_per_move.size(); ++i) {
      EXPECT_LE(r.energy_per_move[i], previous) << "move " << i << " raised the energy";
      previous = r.energy_per_move[i];
    }
    // Strictly lower overall: the noisy winner-take-all start is far from optimal.
    EXPECT_LT(r.final_energy(), 0.5 * r.initial_energy);
    // The reported energy is the energy of the labels returned, recomputed from its definition.
    EXPECT_DOUBLE_EQ(m.energy(r.labels), r.final_energy());
    // Stopping rule: the last full cycle lowered nothing, or max_cycles cycles ran.
    ASSERT_FALSE(r.energy_per_cycle.empty());
    if (r.cycles < o.max_cycles) {
      ASSERT_GE(r.energy_per_cycle.size(), 2u);
      EXPECT_EQ(r.energy_per_cycle.back(), r.energy_per_cycle[r.energy_per_cycle.size() - 2]);
    }
    // Converged, so a local optimum w.r.t. expansion moves: the labels are no worse than any
    // relabelling of one pixel (a move every expansion contains).
    ASSERT_LT(r.cycles, o.max_cycles) << "did not converge in " << o.max_cycles << " cycles";
    cv::Mat labels = r.labels.clone();
    for (const cv::Point q : {cv::Point(10, 10), cv::Point(60, 40), cv::Point(100, 80)})
      for (int l = 0; l < o.num_disparities; ++l) {
        const short keep = labels.at<short>(q);
        labels.at<short>(q) = static_cast<short>(l);
        EXPECT_GE(m.energy(labels), r.final_energy() - 1e-9) << "pixel " << q << " label " << l;
        labels.at<short>(q) = keep;
      }
  }
}

TEST(GraphCutEnergy, CancellationStopsBetweenMoves) {
  const SyntheticPair p = render_planes(kSize, kFront, 2, 7, 8, 4.0);
  gc::GcOptions o;
  o.num_disparities = 12;
  int calls = 0;
  gc::GcMatcher m;
  const gc::GcResult r = m.match(p.left, p.right, o, [&] { return ++calls > 5; });
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.moves, 5);
  EXPECT_EQ(r.energy_per_move.size(), 5u);
  EXPECT_TRUE(r.energy_per_cycle.empty());
  EXPECT_EQ(r.labels.size(), kSize);
}

TEST(GraphCutEnergy, BoostAndOwnMaxFlowGiveTheSameLabels) {
  const SyntheticPair p = render_planes(cv::Size(64, 48), cv::Rect(20, 12, 24, 20), 2, 6, 9, 6.0);
  gc::GcOptions o;
  o.num_disparities = 10;
  gc::GcMatcher own, boost;
  const gc::GcResult a = own.match(p.left, p.right, o);
  o.solver = gc::Solver::kBoost;
  const gc::GcResult b = boost.match(p.left, p.right, o);
  EXPECT_EQ(cv::countNonZero(a.labels != b.labels), 0);
  EXPECT_EQ(a.energy_per_move, b.energy_per_move);
}

// The own max-flow solves strips of rows side by side (cv::parallel_for_) and merges them; the
// cut is unique (what reaches the sink), so the map and every move's energy must be the same at
// any thread count, and the same as with one strip. 96 x 160: four strips of 40 rows.
TEST(GraphCutEnergy, IdenticalLabelsAndEnergiesAtOneAndTwoThreads) {
  const SyntheticPair p = render_planes(cv::Size(96, 160), cv::Rect(30, 40, 40, 70), 2, 8, 12, /*noise_sigma=*/6.0);
  const OpenCvThreadsRestored restore;
  for (const gc::Smoothness smoothness : {gc::Smoothness::kPotts, gc::Smoothness::kTruncatedLinear}) {
    gc::GcOptions o;
    o.num_disparities = 12;
    o.smoothness = smoothness;
    gc::GcMatcher one_thread_matcher, two_threads_matcher;
    cv::setNumThreads(1);
    const gc::GcResult one = one_thread_matcher.match(p.left, p.right, o);
    cv::setNumThreads(2);
    const gc::GcResult two = two_threads_matcher.match(p.left, p.right, o);
    // A second frame on the same matcher (scratch reused) changes nothing either.
    const gc::GcResult again = two_threads_matcher.match(p.left, p.right, o);
    ASSERT_GT(one.moves_changing, 0);
    EXPECT_EQ(cv::countNonZero(one.labels != two.labels), 0);
    EXPECT_EQ(cv::countNonZero(one.labels != again.labels), 0);
    EXPECT_EQ(one.initial_energy, two.initial_energy);
    EXPECT_EQ(one.energy_per_move, two.energy_per_move);
    EXPECT_EQ(one.energy_per_move, again.energy_per_move);
    EXPECT_EQ(one.moves_skipped, two.moves_skipped);
    // The energies are kept from the cuts, not recounted: they must be the labels' energy.
    EXPECT_DOUBLE_EQ(two_threads_matcher.energy(two.labels), two.final_energy());
    double previous = two.initial_energy;
    for (std::size_t i = 0; i < two.energy_per_move.size(); ++i) {
      EXPECT_LE(two.energy_per_move[i], previous) << "move " << i << " raised the energy";
      previous = two.energy_per_move[i];
    }
  }
}

// A prior (stereo.support_points', or search: support_points inside the stage) narrows each
// pixel's labels to a band; the moves then cut only the pixels whose band holds alpha. A prior
// with a wide band everywhere must give the unbanded labels and energies exactly (the banded
// moves' setup is a code path of its own), and a narrow band must hold: every label inside its
// pixel's band, the energy non-increasing and equal to its definition, the same at 1 and 2 threads.
cv::Mat noisy_prior(const cv::Mat& truth, unsigned seed, double invalid_fraction) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.f, 1.f);
  std::uniform_real_distribution<double> uniform(0, 1);
  cv::Mat prior(truth.size(), CV_32FC1);
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x)
      prior.at<float>(y, x) = uniform(rng) < invalid_fraction ? Disparity::kInvalid : truth.at<float>(y, x) + noise(rng);
  return prior;
}

TEST(GraphCutEnergy, AWideBandEverywhereGivesTheUnbandedLabelsAndEnergies) {
  const SyntheticPair p = render_planes(cv::Size(96, 80), cv::Rect(30, 20, 40, 40), 2, 8, 21, /*noise_sigma=*/6.0);
  for (const gc::Smoothness smoothness : {gc::Smoothness::kPotts, gc::Smoothness::kTruncatedLinear}) {
    gc::GcOptions o;
    o.num_disparities = 12;
    o.smoothness = smoothness;
    o.prior_radius = 24;  // every band holds the whole range (the prior is 0..8 + noise)
    const cv::Mat prior = noisy_prior(p.left_truth, 3, 0.2);
    gc::GcMatcher full, banded;
    const gc::GcResult a = full.match(p.left, p.right, o);
    const gc::GcResult b = banded.match(p.left, p.right, o, {}, &prior);
    ASSERT_GT(a.moves_changing, 0);
    EXPECT_EQ(cv::countNonZero(a.labels != b.labels), 0);
    EXPECT_EQ(a.initial_energy, b.initial_energy);
    EXPECT_EQ(a.energy_per_move, b.energy_per_move);
    EXPECT_EQ(b.searched_labels, 12.0);
  }
}

TEST(GraphCutEnergy, ANarrowBandHoldsAndItsEnergiesAreExactAtOneAndTwoThreads) {
  const SyntheticPair p = render_planes(cv::Size(96, 160), cv::Rect(30, 40, 40, 70), 2, 8, 12, /*noise_sigma=*/6.0);
  const OpenCvThreadsRestored restore;
  const cv::Mat prior = noisy_prior(p.left_truth, 5, 0.1);
  cv::Mat spread(prior.size(), CV_32FC1, cv::Scalar(0));
  spread(cv::Rect(0, 0, 48, 160)).setTo(1.5);  // the left half's band one (and a half) px wider
  for (const gc::Smoothness smoothness : {gc::Smoothness::kPotts, gc::Smoothness::kTruncatedLinear}) {
    gc::GcOptions o;
    o.num_disparities = 12;
    o.smoothness = smoothness;
    o.prior_radius = 2;
    o.max_cycles = 4;
    gc::GcMatcher one_thread_matcher, two_threads_matcher;
    cv::setNumThreads(1);
    const gc::GcResult one = one_thread_matcher.match(p.left, p.right, o, {}, &prior, &spread);
    cv::setNumThreads(2);
    const gc::GcResult two = two_threads_matcher.match(p.left, p.right, o, {}, &prior, &spread);
    ASSERT_GT(one.moves_changing, 0);
    EXPECT_EQ(cv::countNonZero(one.labels != two.labels), 0);
    EXPECT_EQ(one.energy_per_move, two.energy_per_move);
    EXPECT_DOUBLE_EQ(two_threads_matcher.energy(two.labels), two.final_energy());
    double previous = two.initial_energy;
    for (std::size_t i = 0; i < two.energy_per_move.size(); ++i) {
      EXPECT_LE(two.energy_per_move[i], previous) << "move " << i << " raised the energy";
      previous = two.energy_per_move[i];
    }
    double searched = 0;
    for (int y = 0; y < prior.rows; ++y)
      for (int x = 0; x < prior.cols; ++x) {
        const short label = two.labels.at<short>(y, x);
        const float mu = prior.at<float>(y, x);
        if (!Disparity::is_valid(mu)) {
          searched += 12;
          continue;
        }
        const float half = 2 + spread.at<float>(y, x);
        const int low = std::clamp(static_cast<int>(std::ceil(mu - half)), 0, 11);
        const int high = std::clamp(static_cast<int>(std::floor(mu + half)), 0, 11);
        searched += high - low + 1;
        EXPECT_GE(label, low) << "pixel " << x << "," << y;
        EXPECT_LE(label, high) << "pixel " << x << "," << y;
      }
    EXPECT_NEAR(two.searched_labels, searched / prior.total(), 1e-9);
    // Against the truth: the band (truth + noise of sigma 1 px, +- 2 px, 3.5 on the left half)
    // excludes the truth at about 5 % of the right half's pixels, but a label within 1 px of it
    // stays inside the band almost everywhere: measured 0.66 % (Potts) and 0.18 % off by > 1 px.
    int off = 0;
    for (int y = 0; y < prior.rows; ++y)
      for (int x = 0; x < prior.cols; ++x) off += std::abs(two.labels.at<short>(y, x) - p.left_truth.at<float>(y, x)) > 1;
    const double off_pct = 100.0 * off / static_cast<double>(prior.total());
    std::cout << "[ figures  ] narrow band: " << off_pct << " % of the labels off the truth by > 1 px\n";
    EXPECT_LT(off_pct, 2.0);
  }
  // A prior of the wrong size or type, or a spread without a prior, is refused.
  gc::GcMatcher m;
  gc::GcOptions o;
  o.num_disparities = 12;
  // A prior far outside the range (any finite value) keeps the nearest label: no overflow.
  const cv::Mat far_above(p.left.size(), CV_32FC1, cv::Scalar(1e30)), far_below(p.left.size(), CV_32FC1, cv::Scalar(-1e30));
  EXPECT_EQ(cv::countNonZero(m.match(p.left, p.right, o, {}, &far_above).labels != 11), 0);
  EXPECT_EQ(cv::countNonZero(m.match(p.left, p.right, o, {}, &far_below, &far_above).labels == 11), 0);
  const cv::Mat small(10, 10, CV_32FC1, cv::Scalar(3));
  EXPECT_THROW(m.match(p.left, p.right, o, {}, &small), visionpipe::Error);
  EXPECT_THROW(m.match(p.left, p.right, o, {}, nullptr, &spread), visionpipe::Error);
}

// The rows_in_use hint: rows without any capacity are skipped by the own solver's setup once they
// are clean. A sequence of cuts on one solver (the same grid, the unused rows changing from cut
// to cut, some used right before) must give the same value and sink side as a fresh solver
// without the hint, with one strip per row and with the default strips.
TEST(GraphCutMaxFlow, TheRowsInUseHintChangesNoCut) {
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> terminal(-30, 30), edge(0, 20), coin(0, 2);
  for (const int min_strip_rows : {1, gc::kDefaultMinStripRows}) {
    auto hinted = gc::make_grid_solver(min_strip_rows);
    for (int trial = 0; trial < 12; ++trial) {
      gc::GridCutProblem g;
      g.resize(37, 53);
      g.rows_in_use.assign(53, 1);
      for (int y = 0; y < 53; ++y) {
        const bool used = coin(rng) != 0;
        g.rows_in_use[static_cast<std::size_t>(y)] = used;
        for (int x = 0; x < 37; ++x) {
          const std::size_t p = static_cast<std::size_t>(y) * 37 + x;
          const int t = terminal(rng);
          g.source[p] = used ? std::max(t, 0) : 0;
          g.sink[p] = used ? std::max(-t, 0) : 0;
          g.right_forward[p] = used ? edge(rng) : 0;
          g.right_backward[p] = used ? edge(rng) : 0;
          g.down_forward[p] = g.down_backward[p] = 0;
        }
      }
      // Vertical edges only between two used rows (an unused row has no capacity either way).
      for (int y = 0; y + 1 < 53; ++y)
        if (g.rows_in_use[static_cast<std::size_t>(y)] && g.rows_in_use[static_cast<std::size_t>(y) + 1])
          for (int x = 0; x < 37; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * 37 + x;
            g.down_forward[p] = edge(rng);
            g.down_backward[p] = edge(rng);
          }
      gc::GridCutProblem plain = g;
      plain.rows_in_use.clear();
      auto fresh = gc::make_grid_solver(min_strip_rows);
      std::vector<std::uint8_t> sink_hinted, sink_fresh;
      const std::int64_t flow = fresh->solve(plain, sink_fresh);
      EXPECT_EQ(hinted->solve(g, sink_hinted), flow) << "trial " << trial;
      EXPECT_EQ(sink_hinted, sink_fresh) << "trial " << trial;
    }
  }
}

// Minimum cut of a tiny grid by enumerating every labelling, against both solvers.
std::int64_t brute_force_cut(const gc::GridCutProblem& g) {
  const int n = static_cast<int>(g.nodes());
  std::int64_t best = std::numeric_limits<std::int64_t>::max();
  for (int mask = 0; mask < (1 << n); ++mask) {
    auto sink = [&](int p) { return (mask >> p) & 1; };
    std::int64_t cut = 0;
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        const int p = y * g.width + x;
        cut += sink(p) ? g.source[p] : g.sink[p];
        if (x + 1 < g.width) {
          if (!sink(p) && sink(p + 1)) cut += g.right_forward[p];
          if (sink(p) && !sink(p + 1)) cut += g.right_backward[p];
        }
        if (y + 1 < g.height) {
          if (!sink(p) && sink(p + g.width)) cut += g.down_forward[p];
          if (sink(p) && !sink(p + g.width)) cut += g.down_backward[p];
        }
      }
    best = std::min(best, cut);
  }
  return best;
}

// The value of the cut a solver's labelling describes.
std::int64_t cut_value(const gc::GridCutProblem& g, const std::vector<std::uint8_t>& sink) {
  std::int64_t cut = 0;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const int p = y * g.width + x;
      cut += sink[p] ? g.source[p] : g.sink[p];
      if (x + 1 < g.width) cut += !sink[p] && sink[p + 1] ? g.right_forward[p] : sink[p] && !sink[p + 1] ? g.right_backward[p] : 0;
      if (y + 1 < g.height)
        cut += !sink[p] && sink[p + g.width] ? g.down_forward[p] : sink[p] && !sink[p + g.width] ? g.down_backward[p] : 0;
    }
  return cut;
}

TEST(GraphCutMaxFlow, BothSolversFindTheMinimumCut) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> terminal(-30, 30), edge(0, 20);
  auto own = gc::make_grid_solver();
  auto boost = gc::make_boost_solver();
  auto one_row_strips = gc::make_grid_solver(/*min_strip_rows=*/1);  // every row a strip, merged
  for (int trial = 0; trial < 60; ++trial) {
    gc::GridCutProblem g;
    const int w = 2 + trial % 3, h = 2 + (trial / 3) % 3;  // up to 4 x 4 = 16 nodes
    g.resize(w, h);
    for (std::size_t p = 0; p < g.nodes(); ++p) {
      const int t = terminal(rng);
      g.source[p] = std::max(t, 0);
      g.sink[p] = std::max(-t, 0);
      g.right_forward[p] = edge(rng);
      g.right_backward[p] = edge(rng);
      g.down_forward[p] = edge(rng);
      g.down_backward[p] = edge(rng);
    }
    const std::int64_t expected = brute_force_cut(g);
    std::vector<std::uint8_t> sink_own, sink_boost;
    EXPECT_EQ(own->solve(g, sink_own), expected) << "trial " << trial;
    EXPECT_EQ(boost->solve(g, sink_boost), expected) << "trial " << trial;
    EXPECT_EQ(cut_value(g, sink_own), expected) << "trial " << trial;
    EXPECT_EQ(sink_own, sink_boost) << "trial " << trial << ": the sink side is what reaches the sink";
    std::vector<std::uint8_t> sink_strips;
    EXPECT_EQ(one_row_strips->solve(g, sink_strips), expected) << "trial " << trial;
    EXPECT_EQ(sink_strips, sink_own) << "trial " << trial;
  }
  // A larger random grid (no brute force): the two solvers agree on value and cut.
  gc::GridCutProblem g;
  g.resize(97, 61);
  for (std::size_t p = 0; p < g.nodes(); ++p) {
    const int t = terminal(rng) * 3;
    g.source[p] = std::max(t, 0);
    g.sink[p] = std::max(-t, 0);
    g.right_forward[p] = edge(rng);
    g.right_backward[p] = edge(rng);
    g.down_forward[p] = edge(rng);
    g.down_backward[p] = edge(rng);
  }
  std::vector<std::uint8_t> sink_own, sink_boost;
  const std::int64_t flow = own->solve(g, sink_own);
  EXPECT_EQ(boost->solve(g, sink_boost), flow);
  EXPECT_EQ(cut_value(g, sink_own), flow);
  EXPECT_EQ(sink_own, sink_boost);
  // Strips: 1 (one region), 2 (the default's at 61 rows), 16 of 3-4 rows; at 1 and 2 threads.
  const OpenCvThreadsRestored restore;
  for (const int min_strip_rows : {1000, gc::kDefaultMinStripRows, 3})
    for (const int threads : {1, 2}) {
      cv::setNumThreads(threads);
      auto striped = gc::make_grid_solver(min_strip_rows);
      std::vector<std::uint8_t> sink_striped;
      EXPECT_EQ(striped->solve(g, sink_striped), flow) << min_strip_rows << " rows, " << threads << " threads";
      EXPECT_EQ(sink_striped, sink_own) << min_strip_rows << " rows, " << threads << " threads";
      EXPECT_EQ(striped->solve(g, sink_striped), flow) << "solved again";
    }
}

// lambda is given for a pair smoothness_width pixels wide and scales with the pair's width (the
// metric reports the one used); smoothness_width 0 keeps it as given.
TEST(GraphCut, LambdaScalesWithThePairsWidth) {
  const SyntheticPair p = render_planes(kSize, kFront, 3, 9, 11, /*noise_sigma=*/2.0);
  visionpipe::Metrics metrics;
  ASSERT_TRUE(match("num_disparities: 16, lambda: 14, smoothness_width: 64", p.left, p.right, nullptr, &metrics));
  EXPECT_EQ(metrics.values.at("gc_lambda"), 28);  // 14 * 128 / 64
  ASSERT_TRUE(match("num_disparities: 16, lambda: 14, smoothness_width: 0", p.left, p.right, nullptr, &metrics));
  EXPECT_EQ(metrics.values.at("gc_lambda"), 14);
  // A ROI's crop is matched with the full pair's lambda: the resolution, not the region, sets it.
  const visionpipe::Roi roi{cv::Rect(40, 20, 40, 40), "left"};
  ASSERT_TRUE(match("num_disparities: 16, lambda: 14, smoothness_width: 64", p.left, p.right, &roi, &metrics));
  EXPECT_EQ(metrics.values.at("gc_lambda"), 28);
  // And the map follows: a doubled lambda is a different energy.
  const auto given = match("num_disparities: 16, lambda: 3, smoothness_width: 0", p.left, p.right);
  const auto doubled = match("num_disparities: 16, lambda: 3, smoothness_width: 64", p.left, p.right);
  const auto explicit_six = match("num_disparities: 16, lambda: 6, smoothness_width: 0", p.left, p.right);
  ASSERT_TRUE(given && doubled && explicit_six);
  EXPECT_EQ(cv::countNonZero(doubled->values != explicit_six->values), 0);
}

// edge_threshold -1: edge_scale times the median 4-neighbour difference of the left image.
TEST(GraphCut, EdgeThresholdFromTheImageFollowsItsContrast) {
  // A checkerboard of 100 and 104: every 4-neighbour difference is 4, so the median (the middle of
  // its grey level's bin, interpolated) is 4 and the threshold 2 x 4.
  cv::Mat checkers(32, 32, CV_8UC1);
  for (int y = 0; y < checkers.rows; ++y)
    for (int x = 0; x < checkers.cols; ++x) checkers.at<std::uint8_t>(y, x) = (x + y) % 2 ? 104 : 100;
  EXPECT_NEAR(gc::image_edge_threshold(checkers, 2.0), 8.0, 1e-9);
  // Twice the contrast (differences of 8): twice the threshold.
  cv::Mat doubled;
  checkers.convertTo(doubled, -1, 2.0, -100);
  EXPECT_NEAR(gc::image_edge_threshold(doubled, 2.0), 16.0, 1e-9);
  // A flat image has no contrast: the threshold's floor of 1 grey level.
  EXPECT_EQ(gc::image_edge_threshold(cv::Mat(16, 16, CV_8UC1, cv::Scalar(50)), 2.0), 1.0);
  // Through the stage: the metric reports it; fixed thresholds are reported as given.
  const SyntheticPair p = render_planes(kSize, kFront, 3, 9, 11, /*noise_sigma=*/2.0);
  visionpipe::Metrics metrics;
  ASSERT_TRUE(match("num_disparities: 16, edge_threshold: -1, edge_scale: 1.5", p.left, p.right, nullptr, &metrics));
  EXPECT_NEAR(metrics.values.at("gc_edge_threshold"), gc::image_edge_threshold(p.left, 1.5), 1e-9);
  ASSERT_TRUE(match("num_disparities: 16, edge_threshold: 8", p.left, p.right, nullptr, &metrics));
  EXPECT_EQ(metrics.values.at("gc_edge_threshold"), 8);
}

// --- real data ---------------------------------------------------------------------------------

TEST(GraphCut, TsukubaNonOccludedErrorIsAtMostTwoAndAHalfPercent) {
  VP_REQUIRE_SHARED_DATA();
  const MiddleburyScene& s = middlebury_scene("tsukuba");
  const auto [left, right] = read_pair(s, cv::IMREAD_COLOR);
  // Default parameters except the range (census, truncated linear, lambda 7 at 450 px: 6 at
  // tsukuba's 384, the support points' band).
  const auto d = match("num_disparities: 16", left, right);
  ASSERT_TRUE(d);
  const double percent = score(s, d->values, "nonocc.png").bad_pct;
  std::cout << "[ figures  ] Tsukuba stereo.gc defaults, colour: " << percent << " % bad > 1 px (nonocc)\n";
  // Issue 5's goal: <= 2.5 % (Kolmogorov-Zabih's program: 2.5 %; BVZ's paper about 2 %); measured
  // 2.32 % with the defaults (grey 2.21 %; 2.40 % with the Potts defaults before them). OpenCV SGBM
  // gives 5.2 % on the same mask, ELAS 5.28 %.
  EXPECT_LE(percent, 2.5);
  // Birchfield–Tomasi with issue 5's energy (gc-bt.yaml, the defaults until issue 20): measured
  // 1.91 % (grey 2.36 %). Tsukuba is the one shared pair where it beats the census defaults (the
  // other five lose, README "Data term"), and it collapses when the views' exposure differs.
  const auto bt = match("num_disparities: 16, data_term: bt, lambda: 10, smoothness_width: 0, edge_factor: 2, max_cycles: 3, "
                        "smoothness: potts, search: full", left, right);
  ASSERT_TRUE(bt);
  const double bt_percent = score(s, bt->values, "nonocc.png").bad_pct;
  std::cout << "[ figures  ] Tsukuba stereo.gc bt (issue 5's energy), colour: " << bt_percent << " % bad > 1 px (nonocc)\n";
  EXPECT_LE(bt_percent, 2.25);
}

// Rank and ZNCC (their defaults: rank 7x7, 2 grey levels per rank level; ZNCC 5x5, 1 grey level per
// 1/32 of 1 - ZNCC) with the default smoothness on tsukuba, grey, plain and with the right view's
// gain, gamma and black level changed. Measured: rank 2.78 -> 2.76 %, zncc 3.42 -> 3.35 % (census,
// the default: 2.21 % grey): both survive the change, where bt collapses to above 90 %. Bounds: the
// larger figure plus about 1 point.
TEST(GraphCut, TsukubaWithTheRankAndZnccTerms) {
  VP_REQUIRE_SHARED_DATA();
  const MiddleburyScene& s = middlebury_scene("tsukuba");
  const ScenePair pair = read_pair(s);
  const cv::Mat altered = radiometrically_altered(pair.right, 1.3, 0.8, 4);
  const struct {
    const char* term;
    double max_pct;
  } bounds[] = {{"rank", 3.75}, {"zncc", 4.25}};
  for (const auto& b : bounds)
    for (const cv::Mat* right : {&pair.right, &altered}) {
      const auto d = match(std::string("num_disparities: 16, data_term: ") + b.term, pair.left, *right);
      ASSERT_TRUE(d);
      const double percent = score(s, d->values, "nonocc.png").bad_pct;
      std::cout << "[ figures  ] Tsukuba stereo.gc " << b.term << (right == &altered ? ", altered" : "") << ": "
                << percent << " % bad > 1 px (nonocc)\n";
      EXPECT_LE(percent, b.max_pct) << b.term;
    }
}

}  // namespace
