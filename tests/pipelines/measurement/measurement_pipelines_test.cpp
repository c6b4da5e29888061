// pipelines/measurement/: every pipeline validates; the Middlebury ones run on the shared data
// (tsukuba at 320x240 and at its native size) and the synthetic ones on sim.scene's pairs (the
// harder one's four matchers scored per region too), each
// writing its metrics and images; the accuracy orderings that hold robustly (SGBM better than BM;
// graph cuts better than BM when stereo.gc is installed; NCC near BM, behind SGBM); the working-distance warning of the
// matchers, in `visionpipe validate`'s output, and the formula behind it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sys/wait.h>

#include <opencv2/imgcodecs.hpp>

#include "../../plugins/stage_test_support.hpp"
#include "measurement_pipelines_support.hpp"
#include "../../plugins/stereo/stereo_test_data.hpp"
#include "matcher_common.hpp"
#include "visionpipe/core/executor.hpp"
#include "visionpipe/core/validate.hpp"

namespace {

using namespace vp_measurement_test;
namespace stereo = visionpipe::stereo;

}  // namespace

TEST(MeasurementPipelines, EveryPipelineValidates) {
  ScratchDir dir;
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(kDir)) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    if (read_text(entry.path()).rfind("%YAML", 0) == 0) continue;  // an OpenCV calibration file
    const auto parsed = core::load_pipeline(entry.path());
    bool uses_gc = false;
    for (const auto& node : parsed.doc.nodes) uses_gc |= node.stage == "stereo.gc";
    if (uses_gc && !has_stage("stereo.gc")) {
      std::cout << "[ skipped  ] " << name << ": stage stereo.gc is not installed\n";
      continue;
    }
    const auto v = validate(name, dir.path());
    EXPECT_TRUE(v.ok()) << core::format_diagnostics(v.diagnostics);
    for (const auto& d : v.diagnostics) EXPECT_NE(d.severity, core::Severity::kWarning) << core::format_diagnostic(d);
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

TEST(MeasurementPipelines, TsukubaAt320x240SgbmBeatsBm) {
  VP_REQUIRE_SHARED_DATA();
  ScratchDir bm_dir, sgbm_dir, wls_dir;
  const auto bm = run("bm.yaml", bm_dir.path());
  const auto sgbm = run("sgbm.yaml", sgbm_dir.path());
  const auto wls = run("sgbm-wls.yaml", wls_dir.path());
  ASSERT_TRUE(bm.count("score") && sgbm.count("score") && wls.count("score"));
  const double bm_bad = bm.at("score").at("nonocc_bad_1px_pct");
  const double sgbm_bad = sgbm.at("score").at("nonocc_bad_1px_pct");
  std::cout << "[ figures  ] tsukuba 320x240 nonocc bad>1px: BM " << bm_bad << " %, SGBM " << sgbm_bad
            << " %, SGBM+WLS " << wls.at("score").at("nonocc_bad_1px_pct") << " %\n";
  // Native: BM 12.9 %, SGBM 5.3 % (shared data README); at 5/6 of the size both stay within about
  // 1 point of that (measured: see the notes), far apart enough for the ordering to be robust.
  EXPECT_LT(sgbm_bad, bm_bad - 3.0);
  EXPECT_LT(bm_bad, 16.0);
  EXPECT_LT(sgbm_bad, 8.0);
  // WLS fills the holes (measured 99.7 %: only the columns no disparity reaches stay empty).
  EXPECT_GT(wls.at("score").at("density_pct"), 99.0);
  EXPECT_GT(wls.at("score").at("density_pct"), sgbm.at("score").at("density_pct"));
  for (const auto* dir : {&bm_dir, &sgbm_dir, &wls_dir}) expect_images(dir->path(), cv::Size(320, 240));
  EXPECT_EQ(bm.at("score").at("images_written_count"), 2);
  ScratchDir ncc_dir;
  const auto ncc = run("ncc.yaml", ncc_dir.path());
  ASSERT_TRUE(ncc.count("score"));
  const double ncc_bad = ncc.at("score").at("nonocc_bad_1px_pct");
  std::cout << "[ figures  ] tsukuba 320x240 nonocc bad>1px: NCC " << ncc_bad << " % at "
            << ncc.at("score").at("density_pct") << " % density\n";
  // Measured 15.3 % (holes from the left-right check counted as bad): about BM's, far behind SGBM.
  EXPECT_LT(ncc_bad, 17.0);
  EXPECT_LT(sgbm_bad, ncc_bad - 3.0);
  EXPECT_GT(ncc.at("match").at("lr_check_invalidated_count"), 0);
  expect_images(ncc_dir.path(), cv::Size(320, 240));
  if (!has_stage("stereo.gc")) {
    std::cout << "[ skipped  ] gc.yaml: stage stereo.gc is not installed\n";
    return;
  }
  ScratchDir gc_dir;
  const auto gc = run("gc.yaml", gc_dir.path());
  ASSERT_TRUE(gc.count("score"));
  const double gc_bad = gc.at("score").at("nonocc_bad_1px_pct");
  std::cout << "[ figures  ] tsukuba 320x240 nonocc bad>1px: GC " << gc_bad << " %\n";
  // Graph cuts is the most accurate of the three in the paper; against BM the margin is large.
  EXPECT_LT(gc_bad, bm_bad);
}

// The right view altered radiometrically (radiometric.yaml: gain 1.3, gamma 0.8, vignetting 0.3,
// +4 DN) on tsukuba at 320x240. Measured: SGBM 5.67 -> 17.02 %, BM 15.24 -> 18.58 % bad > 1 px
// nonocc (BM's x-Sobel prefilter drops most of an exposure difference);
// 3.34 % of the altered samples clip at 255. Graph cuts with Birchfield-Tomasi (radiometric-gc-bt.yaml,
// 3.11 -> 94.3 %) and the census matchers: the next test.
TEST(MeasurementPipelines, RadiometricRightViewOnTsukubaMeetsTheMeasuredBounds) {
  VP_REQUIRE_SHARED_DATA();
  ScratchDir dir;
  std::map<std::string, std::map<std::string, Metrics>> runs;
  for (const char* name : {"sgbm.yaml", "radiometric-sgbm.yaml", "radiometric.yaml"}) {
    fs::create_directories(dir / name);
    runs[name] = run(name, dir / name);
    ASSERT_TRUE(runs[name].count("score")) << name;
  }
  const auto bad = [&](const char* name) { return runs.at(name).at("score").at("nonocc_bad_1px_pct"); };
  std::cout << "[ figures  ] tsukuba 320x240, right view altered, nonocc bad>1px: BM " << bad("radiometric.yaml")
            << " %, SGBM " << bad("radiometric-sgbm.yaml") << " % (unaltered SGBM " << bad("sgbm.yaml") << " %)\n";
  // The alteration reaches the matcher (the stage sits on the right input) and is the one the
  // header describes: the same clipped share in both runs.
  EXPECT_GT(bad("radiometric-sgbm.yaml"), bad("sgbm.yaml") + 8.0);
  const double clipped = runs.at("radiometric-sgbm.yaml").at("altered_right").at("clipped_pct");
  EXPECT_NEAR(clipped, 3.34, 0.01);
  EXPECT_EQ(runs.at("radiometric.yaml").at("altered_right").at("clipped_pct"), clipped);
  // Measured bounds, a point or two of margin.
  EXPECT_LT(bad("radiometric-sgbm.yaml"), 19.0);
  EXPECT_LT(bad("radiometric.yaml"), 20.5);
  expect_images(dir / "radiometric.yaml", cv::Size(320, 240));
}

// The census matchers of issue 20 on tsukuba at 320x240, plain and with the right view altered as
// in radiometric.yaml. Measured (nonocc bad > 1 px): stereo.gc at its defaults (census, truncated
// linear, the support points' search band) 2.86 -> 2.87 % (Potts with the band 4.42 -> 4.41 %), stereo.sgm 4.31 -> 4.45 % (with its 3x3 median; 5.00 -> 5.35 % without), against
// stereo.gc with Birchfield-Tomasi (gc-bt.yaml's energy) 94.3 % on the altered pair; stereo.sgm with lr_check and
// remove_small_segments (sgm-lr.yaml) 5.98 % with its holes counted as bad, at 96.8 % density
// (7.21 % at 95.4 % before the median). Deterministic matchers: the bounds are the figures plus
// about a point.
TEST(MeasurementPipelines, CensusMatchersHoldUpUnderTheRadiometricChange) {
  VP_REQUIRE_SHARED_DATA();
  ScratchDir dir;
  std::map<std::string, std::map<std::string, Metrics>> runs;
  for (const char* name : {"gc.yaml", "radiometric-gc.yaml", "sgm.yaml", "radiometric-sgm.yaml",
                           "radiometric-gc-bt.yaml", "sgm-lr.yaml"}) {
    fs::create_directories(dir / name);
    runs[name] = run(name, dir / name);
    ASSERT_TRUE(runs[name].count("score")) << name;
  }
  const auto bad = [&](const char* name) { return runs.at(name).at("score").at("nonocc_bad_1px_pct"); };
  std::cout << "[ figures  ] tsukuba 320x240 nonocc bad>1px, plain -> right view altered: GC census "
            << bad("gc.yaml") << " -> " << bad("radiometric-gc.yaml") << " %, SGM " << bad("sgm.yaml")
            << " -> " << bad("radiometric-sgm.yaml") << " %, GC bt -> " << bad("radiometric-gc-bt.yaml")
            << " %; SGM + lr_check + small segments " << bad("sgm-lr.yaml") << " %\n";
  EXPECT_LT(bad("gc.yaml"), 4.0);
  EXPECT_LT(bad("radiometric-gc.yaml"), 4.0);
  EXPECT_LT(bad("sgm.yaml"), 5.25);
  EXPECT_LT(bad("radiometric-sgm.yaml"), 5.5);
  // Birchfield-Tomasi collapses on the same altered pair: the comparison the census term is for.
  EXPECT_GT(bad("radiometric-gc-bt.yaml"), 80.0);
  // The post-processing stages ran and removed pixels, and what is left is still mostly right.
  EXPECT_GT(runs.at("sgm-lr.yaml").at("check").at("invalidated_count"), 0);
  EXPECT_GT(runs.at("sgm-lr.yaml").at("despeckle").at("invalidated_count"), 0);
  EXPECT_LT(bad("sgm-lr.yaml"), 7.0);
  expect_images(dir / "sgm-lr.yaml", cv::Size(320, 240));
}

// stereo.gc's search band (issue 20): its own support points (gc.yaml, the default), a
// stereo.support_points node's prior (gc-prior.yaml, the same library and defaults: the same map)
// and no band (gc-full.yaml), tsukuba at 320x240. Measured (nonocc bad > 1 px): 2.86, 2.86,
// 3.01 %, the band 12.6 of 16 labels a pixel. Bounds: the figures plus about a point.
TEST(MeasurementPipelines, GraphCutSearchBandFromItsOwnPointsOrAPriorNode) {
  VP_REQUIRE_SHARED_DATA();
  if (!has_stage("stereo.gc") || !has_stage("stereo.support_points"))
    GTEST_SKIP() << "stage stereo.gc or stereo.support_points is not installed";
  ScratchDir dir;
  std::map<std::string, std::map<std::string, Metrics>> runs;
  for (const char* name : {"gc.yaml", "gc-prior.yaml", "gc-full.yaml"}) {
    fs::create_directories(dir / name);
    runs[name] = run(name, dir / name);
    ASSERT_TRUE(runs[name].count("score") && runs[name].count("match")) << name;
  }
  const auto bad = [&](const char* name) { return runs.at(name).at("score").at("nonocc_bad_1px_pct"); };
  const auto searched = [&](const char* name) { return runs.at(name).at("match").at("gc_searched_labels"); };
  std::cout << "[ figures  ] tsukuba 320x240 nonocc bad>1px: GC band " << bad("gc.yaml") << " % (" << searched("gc.yaml")
            << " labels), prior node " << bad("gc-prior.yaml") << " %, full " << bad("gc-full.yaml") << " %\n";
  EXPECT_EQ(bad("gc.yaml"), bad("gc-prior.yaml"));
  EXPECT_EQ(searched("gc.yaml"), searched("gc-prior.yaml"));
  EXPECT_LT(searched("gc.yaml"), 14.0);
  EXPECT_EQ(searched("gc-full.yaml"), 16.0);
  EXPECT_LT(bad("gc.yaml"), 4.0);
  EXPECT_LT(bad("gc-full.yaml"), 4.0);
  expect_images(dir / "gc-prior.yaml", cv::Size(320, 240));
}

// Runs each pipeline (tsukuba at 320x240) and checks its nonocc bad > 1 px against its bound.
static void expect_tsukuba_bounds(const std::vector<std::pair<const char*, double>>& bounds) {
  ScratchDir dir;
  for (const auto& [name, bound] : bounds) {
    fs::create_directories(dir / name);
    const auto metrics = run(name, dir / name);
    ASSERT_TRUE(metrics.count("score")) << name;
    const double bad = metrics.at("score").at("nonocc_bad_1px_pct");
    std::cout << "[ figures  ] tsukuba 320x240 " << name << ": " << bad << " % bad > 1 px nonocc\n";
    EXPECT_LT(bad, bound) << name;
  }
}

// The rank and ZNCC data terms of both matchers (issue 20) on tsukuba at 320x240, plain and with
// the right view altered. Measured (nonocc bad > 1 px), plain -> altered: stereo.gc rank 3.56 ->
// 6.91 %, zncc 4.65 -> 5.40 %; stereo.sgm rank 5.17 -> 8.60 %, zncc 6.29 -> 7.96 %. Bounds: the
// figures plus about a point; each far below bt's collapse on the altered pair (above 80 %).
TEST(MeasurementPipelines, RankAndZnccTermsHoldUpUnderTheRadiometricChange) {
  VP_REQUIRE_SHARED_DATA();
  expect_tsukuba_bounds({
      {"gc-rank.yaml", 4.5},  {"radiometric-gc-rank.yaml", 8.0},  {"gc-zncc.yaml", 5.75},
      {"radiometric-gc-zncc.yaml", 6.5}, {"sgm-rank.yaml", 6.25}, {"radiometric-sgm-rank.yaml", 9.75},
      {"sgm-zncc.yaml", 7.25}, {"radiometric-sgm-zncc.yaml", 9.0},
  });
}

// The gradient term (issue 20) on tsukuba at 320x240: sgm-gradient.yaml (weight 1, truncation 4)
// measured 4.08 % against sgm.yaml's 4.31 %; gc-gradient.yaml (weight 0.125, truncation 8) 2.92 %
// against gc.yaml's 2.86 % (4.48 against 4.42 % with the Potts defaults before). Bounds: stereo.sgm's
// between its figure and the default's (the term helps on tsukuba), stereo.gc's the figure plus
// about half a point.
TEST(MeasurementPipelines, GradientTermPipelinesMeetTheMeasuredBounds) {
  VP_REQUIRE_SHARED_DATA();
  expect_tsukuba_bounds({{"sgm-gradient.yaml", 4.25}, {"gc-gradient.yaml", 3.5}});
}

// stereo.support_points' prior narrowing stereo.sgm (sgm-prior.yaml) on the six shared pairs at
// 320x240 (base.yaml's --set lines), and on tsukuba with the right view altered
// (radiometric-sgm-prior.yaml). Measured (nonocc bad > 1 px; nonocc-lr for sawtooth and map),
// sgm.yaml -> sgm-prior.yaml: tsukuba 4.31 -> 4.41, venus 0.94 -> 0.94, sawtooth 0.89 -> 0.95, map
// 0.30 -> 0.28, cones 4.33 -> 4.28, teddy 5.84 -> 5.87 %; altered tsukuba 4.45 -> 4.44 %. The prior
// is no win at this size (the README says so); the bounds (figure plus about a point) say it
// costs no real accuracy either, and the prior stage ran and kept points.
TEST(MeasurementPipelines, SupportPointPriorOnTheSixPairsMeetsTheMeasuredBounds) {
  VP_REQUIRE_SHARED_DATA();
  if (!has_stage("stereo.support_points")) GTEST_SKIP() << "stage stereo.support_points is not installed";
  const fs::path data = shared_data_dir();
  struct Pair {
    std::string name, folder, left, right, gt, mask;
    int scale, disparities;
    double max_bad_pct;
  };
  const Pair pairs[] = {
      {"tsukuba", "middlebury2001/tsukuba", "scene1.row3.col3.ppm", "scene1.row3.col4.ppm", "truedisp.row3.col3.pgm",
       "nonocc", 16, 16, 5.5},
      {"venus", "middlebury2001/venus", "im2.ppm", "im6.ppm", "disp2.pgm", "nonocc", 8, 16, 2.0},
      {"sawtooth", "middlebury2001/sawtooth", "im2.ppm", "im6.ppm", "disp2.pgm", "nonocc-lr", 8, 16, 2.0},
      {"map", "middlebury2001/map", "im0.pgm", "im1.pgm", "disp0.pgm", "nonocc-lr", 8, 48, 1.25},
      {"cones", "middlebury2003/cones", "im2.ppm", "im6.ppm", "disp2.pgm", "nonocc", 4, 48, 5.25},
      {"teddy", "middlebury2003/teddy", "im2.ppm", "im6.ppm", "disp2.pgm", "nonocc", 4, 48, 7.0},
  };
  ScratchDir dir;
  for (const Pair& p : pairs) {
    const fs::path folder = data / p.folder;
    const std::string range = std::to_string(p.disparities);
    fs::create_directories(dir / p.name);
    const auto metrics = run("sgm-prior.yaml", dir / p.name,
                             {"left.files=[" + (folder / p.left).string() + "]",
                              "right.files=[" + (folder / p.right).string() + "]",
                              "score.ground_truth=" + (folder / p.gt).string(), "score.scale=" + std::to_string(p.scale),
                              "score.masks=[" + (folder / (p.mask + ".png")).string() + "]",
                              "score.error_mask=" + p.mask, "match.num_disparities=" + range,
                              "prior.num_disparities=" + range});
    ASSERT_TRUE(metrics.count("score") && metrics.count("prior")) << p.name;
    const double bad = metrics.at("score").at(p.mask + "_bad_1px_pct");
    std::cout << "[ figures  ] " << p.name << " 320x240 sgm-prior.yaml: " << bad << " % bad > 1 px " << p.mask << ", "
              << metrics.at("prior").at("support_points_count") << " support points\n";
    EXPECT_LT(bad, p.max_bad_pct) << p.name;
    EXPECT_GT(metrics.at("prior").at("support_points_count"), 500) << p.name;
  }
  fs::create_directories(dir / "radiometric");
  const auto altered = run("radiometric-sgm-prior.yaml", dir / "radiometric");
  ASSERT_TRUE(altered.count("score"));
  const double altered_bad = altered.at("score").at("nonocc_bad_1px_pct");
  std::cout << "[ figures  ] tsukuba 320x240 radiometric-sgm-prior.yaml: " << altered_bad << " % bad > 1 px\n";
  EXPECT_LT(altered_bad, 5.5);
  expect_images(dir / "radiometric", cv::Size(320, 240));
}

TEST(MeasurementPipelines, NativeResolutionReproducesTheReadmeFigures) {
  VP_REQUIRE_SHARED_DATA();
  ScratchDir bm_dir, sgbm_dir;
  const auto bm = run("native.yaml", bm_dir.path());
  const auto sgbm = run("native-sgbm.yaml", sgbm_dir.path());
  ASSERT_TRUE(bm.count("score") && sgbm.count("score"));
  // The README rounds to 0.1 %.
  EXPECT_NEAR(bm.at("score").at("nonocc_bad_1px_pct"), 12.9, 0.1);
  EXPECT_NEAR(sgbm.at("score").at("nonocc_bad_1px_pct"), 5.3, 0.1);
  expect_images(bm_dir.path(), cv::Size(384, 288));
}

TEST(MeasurementPipelines, SyntheticPairRunsWithoutSharedData) {
  ScratchDir bm_dir, sgbm_dir;
  const auto bm = run("synthetic-base.yaml", bm_dir.path());
  const auto sgbm = run("synthetic-sgbm.yaml", sgbm_dir.path());
  ASSERT_TRUE(bm.count("score") && sgbm.count("score"));
  const double bm_bad = bm.at("score").at("bad_1px_pct");
  const double sgbm_bad = sgbm.at("score").at("bad_1px_pct");
  std::cout << "[ figures  ] synthetic 320x240 bad>1px (all pixels with a surface): BM " << bm_bad << " %, SGBM "
            << sgbm_bad << " %; mean abs error BM " << bm.at("score").at("mean_abs_error_px") << " px, SGBM "
            << sgbm.at("score").at("mean_abs_error_px") << " px\n";
  // Every pixel hits a surface (the wall and floor fill the view): all 76800 are scored.
  EXPECT_EQ(bm.at("score").at("evaluated_count"), 320.0 * 240.0);
  // Bounds: see the measured figures in the notes; these leave a few points of margin.
  EXPECT_LT(bm_bad, 35.0);
  EXPECT_LT(sgbm_bad, bm_bad);
  EXPECT_LT(sgbm.at("score").at("mean_abs_error_px"), 1.0);
  expect_images(bm_dir.path(), cv::Size(320, 240));
}

TEST(MeasurementPipelines, SyntheticGraphCutsBeatsBmWhenInstalled) {
  if (!has_stage("stereo.gc")) GTEST_SKIP() << "stage stereo.gc is not installed";
  ScratchDir bm_dir, gc_dir;
  const auto bm = run("synthetic-base.yaml", bm_dir.path());
  const auto gc = run("synthetic-gc.yaml", gc_dir.path());
  ASSERT_TRUE(bm.count("score") && gc.count("score"));
  std::cout << "[ figures  ] synthetic 320x240 bad>1px: GC " << gc.at("score").at("bad_1px_pct") << " %\n";
  // Measured: GC 4.35 % (4.96 % with Potts, 11.3 % with Birchfield-Tomasi), BM 30.7 % (BM leaves the occlusions and
  // the 47 left columns empty).
  EXPECT_LT(gc.at("score").at("bad_1px_pct"), bm.at("score").at("bad_1px_pct"));
}

TEST(MeasurementPipelines, GeneralTriangulationOnAToedInPairMeetsOneMillimetre) {
  if (!has_stage("geometry.triangulate_general") || !has_stage("detect.hough_circle"))
    GTEST_SKIP() << "the geometry or detect plugin is not installed";
  ScratchDir dir;
  const auto v = validate("general-localization.yaml", dir.path());
  ASSERT_TRUE(v.ok()) << core::format_diagnostics(v.diagnostics);
  core::RunOptions options;
  options.output_dir = dir.path();
  options.max_frames = 1;  // two 2448 x 2048 renders take a few seconds
  options.threads = 2;
  const auto result = core::run_pipeline(v.pipeline, registry(), options);
  ASSERT_TRUE(result.ok) << (result.failure ? result.failure->str() : "");
  const auto& evaluation = result.metrics.at("evaluate");
  ASSERT_EQ(evaluation.at("matched_count"), 1.0);
  std::cout << "[ figures  ] toed-in pair, general triangulation, frame 0: " << evaluation.at("mean_error_mm")
            << " mm\n";
  // Measured 0.18 mm on frame 0 (0.15 mm mean over the 10 positions); the static-target goal is
  // 2 mm, and a calibration that ignored the 6 deg rotation would be off by centimetres.
  EXPECT_LE(evaluation.at("mean_error_mm"), 1.0);
  EXPECT_TRUE(fs::exists(dir / "errors.csv"));
}

// --- the working-distance warning -----------------------------------------------------------------

TEST(WorkingRange, FocalLengthAndExpectedDisparity) {
  // FOV 90 deg: tan(45) = 1, f = W / 2.
  EXPECT_NEAR(stereo::focal_length_px(640, 90), 320.0, 1e-9);
  // The synthetic pair: f = 300 px at 56.145 deg over 320 px.
  EXPECT_NEAR(stereo::focal_length_px(320, 2 * std::atan(160.0 / 300.0) * 180 / std::numbers::pi), 300.0, 1e-9);
  EXPECT_NEAR(stereo::expected_disparity_px(0.1, 1.0, 90, 640), 32.0, 1e-9);   // f B / Z = 320 * 0.1 / 1
  EXPECT_NEAR(stereo::expected_disparity_px(0.1, 0.5, 90, 640), 64.0, 1e-9);   // half the distance, twice d
  EXPECT_NEAR(stereo::expected_disparity_px(0.2, 1.0, 90, 1280), 128.0, 1e-9); // linear in B and W
  // Searched d in [min, min + num - 1]: reaching 32 px from 0 needs 33 values -> 48.
  EXPECT_EQ(stereo::num_disparities_to_reach(32.0, 0), 48);
  EXPECT_EQ(stereo::num_disparities_to_reach(31.0, 0), 32);
  EXPECT_EQ(stereo::num_disparities_to_reach(31.2, 0), 48) << "0..31 stops short of 31.2";
  EXPECT_EQ(stereo::num_disparities_to_reach(100.0, 64), 48);
  EXPECT_EQ(stereo::num_disparities_to_reach(3.0, 0), 16);
}

TEST(WorkingRange, ProblemOnlyWhenTheRangeFallsShort) {
  stereo::WorkingRange r{1.0, 0.1, 90, 640};  // d = 32 px at the working distance
  EXPECT_EQ(stereo::search_range_problem(r, 0, 48), "") << "0..47 covers 32";
  EXPECT_EQ(stereo::search_range_problem(r, 16, 32), "") << "16..47 covers 32";
  const std::string m = stereo::search_range_problem(r, 0, 32);  // 0..31 < 32
  EXPECT_NE(m.find("searches disparities 0..31 px"), std::string::npos) << m;
  EXPECT_NE(m.find("32.000 px"), std::string::npos) << m;
  EXPECT_NE(m.find("nothing nearer than 1.032 m"), std::string::npos) << m << ": f B / 31 = 32 / 31";
  EXPECT_NE(m.find("set num_disparities: 48"), std::string::npos) << m;
  EXPECT_EQ(stereo::search_range_problem({0.0, 0.1, 90, 640}, 0, 16), "") << "working distance 0: no check";
  const std::string incomplete = stereo::search_range_problem({1.0, 0.1, 0, 0}, 0, 16);
  EXPECT_NE(incomplete.find("working_distance_m is set but horizontal_fov_deg, image_width_px are not"),
            std::string::npos) << incomplete;
  EXPECT_EQ(stereo::missing_geometry_problem({1.0, 0.0, 90, 640}),
            "is set but baseline_m is not: the search range cannot be checked against the working distance");
  EXPECT_EQ(stereo::missing_geometry_problem({1.0, 0.1, 90, 640}), "");
}

TEST(WorkingRange, MatchersDeclareTheCheckAndPassWhenCovered) {
  for (const std::string stage : {"stereo.bm", "stereo.sgbm", "stereo.gc", "stereo.ncc"}) {
    SCOPED_TRACE(stage);
    const auto* entry = registry().find_stage(stage);
    ASSERT_NE(entry, nullptr);
    std::set<std::string> names;
    for (const auto& p : entry->info.contract.params) names.insert(p.name);
    for (const char* n : {"working_distance_m", "baseline_m", "horizontal_fov_deg", "image_width_px"})
      EXPECT_TRUE(names.count(n)) << n;
    // Covered: the harness builds it (a warning would be reported as a problem there).
    ScratchDir dir;
    EXPECT_NO_THROW(make_stage("stage: " + stage + "\nparams: {num_disparities: 48, working_distance_m: 1.0, "
                                                   "baseline_m: 0.1, horizontal_fov_deg: 90, image_width_px: 640}\n",
                               dir.path()));
    // Not covered: at 0.3 m the disparity is f*B/Z = 320 * 0.1 / 0.3 = 107 px, beyond 0..47. The
    // stage is still built (a warning, as in `visionpipe validate`) and the harness lists it.
    const auto short_range =
        make_stage("stage: " + stage + "\nparams: {num_disparities: 48, working_distance_m: 0.3, "
                                       "baseline_m: 0.1, horizontal_fov_deg: 90, image_width_px: 640}\n",
                   dir.path());
    ASSERT_EQ(short_range.parameter_warnings().size(), 1u);
    EXPECT_NE(short_range.parameter_warnings()[0].find("key 'num_disparities'"), std::string::npos)
        << short_range.parameter_warnings()[0];
    // Bad values of the new parameters are errors like any other.
    const std::string m = error_of([&] {
      make_stage("stage: " + stage + "\nparams: {working_distance_m: -1, horizontal_fov_deg: 200}\n", dir.path());
    });
    EXPECT_NE(m.find("working_distance_m"), std::string::npos) << m;
    EXPECT_NE(m.find("horizontal_fov_deg"), std::string::npos) << m;
  }
}

namespace {

struct CliResult {
  int status = -1;
  std::string out;
};
CliResult run_cli(const std::string& args) {
  CliResult r;
  const std::string command = std::string(VISIONPIPE_CLI) + " " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) r.out.append(buffer, n);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// 1-based line of the first line of `file` containing `text`.
int line_of(const fs::path& file, const std::string& text) {
  const std::string all = read_text(file);
  size_t at = all.find(text);
  if (at == std::string::npos) return 0;
  int line = 1;
  for (size_t i = 0; i < at; ++i) line += all[i] == '\n';
  return line;
}

}  // namespace

TEST(WorkingRange, ValidateWarnsWithFileLineAndKeyAndExitsZero) {
  const fs::path file = kDir / "synthetic-base.yaml";
  // Declared covered: no warning.
  CliResult r = run_cli("validate " + file.string());
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
  // A nearer working distance than 48 disparities reach (f B / 0.5 m = 60 px > 47).
  r = run_cli("validate " + file.string() + " --set match.working_distance_m=0.5");
  EXPECT_EQ(r.status, 0) << r.out;
  const int line = line_of(file, "num_disparities: 48");
  ASSERT_GT(line, 0);
  const std::string where = file.string() + ":" + std::to_string(line) + ":";
  EXPECT_NE(r.out.find(where), std::string::npos) << r.out << "(expected " << where << ")";
  EXPECT_NE(r.out.find("warning: node 'match', key 'num_disparities': searches disparities 0..47 px"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("set num_disparities: 64"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[param_warning]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ok, 4 nodes, 1 warning"), std::string::npos) << r.out;
  // JSON: ok stays true, one warning.
  r = run_cli("validate " + file.string() + " --set match.working_distance_m=0.5 --format json");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("\"ok\": true"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"warnings\": 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"severity\": \"warning\""), std::string::npos) << r.out;
  // Working distance without the geometry: a warning on working_distance_m.
  r = run_cli("validate " + file.string() + " --set match.baseline_m=0");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("warning: node 'match', key 'working_distance_m': is set but baseline_m is not"),
            std::string::npos) << r.out;
  // The same for SGBM.
  r = run_cli("validate " + (kDir / "synthetic-sgbm.yaml").string() + " --set match.working_distance_m=0.5");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("key 'num_disparities': searches disparities 0..47 px"), std::string::npos) << r.out;
  // `describe` lists the parameters.
  r = run_cli("describe stereo.bm");
  EXPECT_NE(r.out.find("working_distance_m"), std::string::npos) << r.out;
}
