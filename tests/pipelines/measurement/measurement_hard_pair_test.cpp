// The harder rendered pair of issue 20 (share/scenes/measurement_hard_pair.yaml: 560x380, 24..107
// px, large plain surfaces, an exposure difference; pipelines/measurement/synthetic-hard-*.yaml):
// SGBM, stereo.sgm and stereo.gc at their defaults against the scene's exact disparity, scored over
// the whole image and per region. A binary of its own so that the sanitizer build can leave it out
// (label sanitizer_skip: graph cuts over 112 labels at 560x380 take minutes under ASan).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "measurement_pipelines_support.hpp"

namespace {

using namespace vp_measurement_test;

}  // namespace

// --- the harder synthetic pair (issue 20) -----------------------------------------------------------

namespace {

const fs::path kHardScenes = fs::path(VISIONPIPE_SOURCE_DIR) / "share/scenes";

// Bad > 1 px (no disparity counted as bad) of a synthetic-hard run's map over three regions of
// share/scenes/measurement_hard_pair.yaml, found from the exact disparity the run saved
// (disparity/truth_000000.pfm), every region without the pixels the right view cannot see:
// those occluded by a nearer surface (a pixel to the right that lands left of it in the right
// view) or beyond the right view's left edge. The plain wall is every pixel of 24.0 px (3.2 m;
// the poster on it is at 24.15 px, the floor meets it below 24.1 px); the cabinet's plain front
// face the pixels of 42.3..48.1 px right of column 300 (nothing else there has those: the board is
// left of column 210, the ball and pedestal end at column 295, the floor stays below 38.1 px); the
// textured surfaces the other visible pixels.
struct HardPairRegions {
  double visible = 0, wall = 0, cabinet = 0, textured = 0;  // bad > 1 px, pct
  int visible_count = 0, wall_count = 0, cabinet_count = 0, textured_count = 0;
};

HardPairRegions score_hard_pair_regions(const fs::path& dir) {
  const cv::Mat truth = cv::imread((dir / "disparity/truth_000000.pfm").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat map = cv::imread((dir / "disparity/disparity_000000.pfm").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(truth.type(), CV_32FC1);
  EXPECT_EQ(map.type(), CV_32FC1);
  EXPECT_EQ(map.size(), truth.size());
  HardPairRegions r;
  if (truth.type() != CV_32FC1 || map.type() != CV_32FC1 || map.size() != truth.size()) return r;
  int visible_bad = 0, wall_bad = 0, cabinet_bad = 0, textured_bad = 0;
  for (int y = 0; y < truth.rows; ++y) {
    float leftmost_right_x = std::numeric_limits<float>::infinity();  // of the pixels right of x
    for (int x = truth.cols - 1; x >= 0; --x) {
      const float d = truth.at<float>(y, x), right_x = static_cast<float>(x) - d;
      const bool visible = std::isfinite(d) && right_x >= 0 && right_x <= leftmost_right_x + 0.5f;
      if (std::isfinite(d)) leftmost_right_x = std::min(leftmost_right_x, right_x);
      if (!visible) continue;
      const float m = map.at<float>(y, x);
      const bool bad = !std::isfinite(m) || std::abs(m - d) > 1.0f;
      ++r.visible_count;
      visible_bad += bad;
      if (std::abs(d - 24.0f) < 0.01f) {
        ++r.wall_count;
        wall_bad += bad;
      } else if (x >= 300 && d > 42.3f && d < 48.1f) {
        ++r.cabinet_count;
        cabinet_bad += bad;
      } else {
        ++r.textured_count;
        textured_bad += bad;
      }
    }
  }
  const auto pct = [](int bad, int count) { return count > 0 ? 100.0 * bad / count : 100.0; };
  r.visible = pct(visible_bad, r.visible_count);
  r.wall = pct(wall_bad, r.wall_count);
  r.cabinet = pct(cabinet_bad, r.cabinet_count);
  r.textured = pct(textured_bad, r.textured_count);
  return r;
}

struct HardPairRun {
  Metrics score, match;
  HardPairRegions regions;
};

// Runs synthetic-hard-`variant`.yaml on `scene` (a file of share/scenes) into dir/variant.
HardPairRun run_hard_pair(const std::string& variant, const std::string& scene, const fs::path& dir) {
  const std::string name = "synthetic-hard-" + variant + ".yaml";
  fs::create_directories(dir / variant);
  auto metrics = run(name, dir / variant, {"scene.scene=" + (kHardScenes / scene).string()});
  HardPairRun r;
  EXPECT_TRUE(metrics.count("score") && metrics.count("match")) << name;
  if (!metrics.count("score")) return r;
  r.score = metrics.at("score");
  r.match = metrics.at("match");
  r.regions = score_hard_pair_regions(dir / variant);
  std::cout << "[ figures  ] " << scene << " " << name << ": bad>1px " << r.score.at("bad_1px_pct") << " %, bad>2px "
            << r.score.at("bad_2px_pct") << " % (all pixels); visible " << r.regions.visible << " %, plain wall "
            << r.regions.wall << " %, plain cabinet face " << r.regions.cabinet << " %, textured " << r.regions.textured
            << " %\n";
  return r;
}

}  // namespace

// SGBM, stereo.sgm and stereo.gc (band and full search) at their defaults on the harder synthetic
// pair (share/scenes/measurement_hard_pair.yaml, 560x380, 24..107 px, the right view exposed 1.2x
// - 8; synthetic-hard-base.yaml's table). Measured bad > 1 px, all pixels: SGBM 66.27, SGM 55.59,
// GC 53.85, GC full 49.93 %; the textured surfaces the right view sees 26.08, 2.01, 5.55, 6.59 %;
// the plain wall 93.77, 94.47, 83.47, 63.46 %; the plain cabinet face 98.65, 98.26, 100, 100 %
// (GC with the Potts defaults before: all 57.12 / 53.96 %, textured 13.04 / 13.77 %). The
// plain surfaces fail for every matcher (nothing there but noise to match); the textured ones are
// where the matchers differ. Deterministic matchers and renderer: the bounds are the figures plus
// about a point.
TEST(MeasurementPipelines, SyntheticHardPairMeetsTheMeasuredBounds) {
  if (!has_stage("stereo.gc") || !has_stage("stereo.sgm")) GTEST_SKIP() << "stage stereo.gc or stereo.sgm is not installed";
  ScratchDir dir;
  std::map<std::string, HardPairRun> runs;
  for (const char* variant : {"base", "sgm", "gc", "gc-full"})
    runs[variant] = run_hard_pair(variant, "measurement_hard_pair.yaml", dir.path());
  ASSERT_EQ(runs.size(), 4u);
  for (const auto& [variant, r] : runs) ASSERT_TRUE(r.score.count("bad_1px_pct")) << variant;
  // Every pixel has a surface, and the regions are the size the scene file says.
  EXPECT_EQ(runs.at("base").score.at("evaluated_count"), 560.0 * 380.0);
  const HardPairRegions& regions = runs.at("gc").regions;
  EXPECT_GT(regions.wall_count, 45000);
  EXPECT_GT(regions.cabinet_count, 20000);
  EXPECT_GT(regions.textured_count, 80000);
  const auto bad1 = [&](const char* v) { return runs.at(v).score.at("bad_1px_pct"); };
  const auto bad2 = [&](const char* v) { return runs.at(v).score.at("bad_2px_pct"); };
  EXPECT_LT(bad1("base"), 67.5);
  EXPECT_LT(bad1("sgm"), 56.75);
  EXPECT_LT(bad1("gc"), 55.0);
  EXPECT_LT(bad1("gc-full"), 51.0);
  EXPECT_LT(bad2("gc"), bad1("gc"));
  const auto textured = [&](const char* v) { return runs.at(v).regions.textured; };
  EXPECT_LT(textured("base"), 27.0);
  EXPECT_LT(textured("sgm"), 3.0);
  EXPECT_LT(textured("gc"), 6.5);
  EXPECT_LT(textured("gc-full"), 7.5);
  // The finding the README states: on the plain wall the full search beats the band.
  EXPECT_LT(runs.at("gc-full").regions.wall, 64.5);
  EXPECT_LT(runs.at("gc-full").regions.wall, runs.at("gc").regions.wall - 10.0);
  // The band is what the default searches: fewer labels than the range.
  EXPECT_LT(runs.at("gc").match.at("gc_searched_labels"), 60.0);
  EXPECT_EQ(runs.at("gc-full").match.at("gc_searched_labels"), 112.0);
  // Not expect_images: most pixels are wrong here, by design of the scene.
  for (const char* file : {"disparity/disparity_000000.png", "disparity/error_000000.png"})
    EXPECT_EQ(cv::imread((dir / "gc" / file).string()).size(), cv::Size(560, 380)) << file;
}

// The same pair with both views exposed alike (measurement_hard_pair_same_exposure.yaml): what the
// exposure difference costs each matcher. Measured bad > 1 px, all pixels (exposure differing ->
// alike): SGBM 66.27 -> 65.30, SGM 55.59 -> 55.56, GC 53.85 -> 49.66 %; on the textured surfaces
// 26.08 -> 25.30, 2.01 -> 2.07, 5.55 -> 6.38 %. Bounds: the figures plus about a point.
TEST(MeasurementPipelines, SyntheticHardPairExposedAlikeMeetsTheMeasuredBounds) {
  if (!has_stage("stereo.gc") || !has_stage("stereo.sgm")) GTEST_SKIP() << "stage stereo.gc or stereo.sgm is not installed";
  ScratchDir dir;
  std::map<std::string, HardPairRun> runs;
  for (const char* variant : {"base", "sgm", "gc"})
    runs[variant] = run_hard_pair(variant, "measurement_hard_pair_same_exposure.yaml", dir.path());
  for (const auto& [variant, r] : runs) ASSERT_TRUE(r.score.count("bad_1px_pct")) << variant;
  const auto bad1 = [&](const char* v) { return runs.at(v).score.at("bad_1px_pct"); };
  EXPECT_LT(bad1("base"), 66.5);
  EXPECT_LT(bad1("sgm"), 56.75);
  EXPECT_LT(bad1("gc"), 51.0);
  EXPECT_LT(runs.at("base").regions.textured, 26.25);
  EXPECT_LT(runs.at("sgm").regions.textured, 3.0);
  EXPECT_LT(runs.at("gc").regions.textured, 7.5);
}

