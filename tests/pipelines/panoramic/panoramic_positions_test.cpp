// pipelines/panoramic/positions.yaml through the visionpipe CLI: the panoramic paper's binocular
// experiment, 20 random positions 1.5 m in front of each pair. Measured rmse_distance_m (Eq. 9):
// 0.0107, 0.0101, 0.0111, 0.0127 m for pairs I-IV (the paper: 0.145-0.194 m; the goal:
// 0.05 m). Bounds: every pair scores its 20 positions and no other, RMSE under 0.02 m, the signed
// range bias within 10 mm (measured -5.5 to +1.9 mm). Also the circling (trajectory.yaml), the
// land -> water -> land run (land_underwater.yaml) and the formation (formation.yaml).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../../core/cli/process.hpp"
#include "../../plugins/stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::cli_test::ProcessResult;
using visionpipe::cli_test::run_process;

}  // namespace

TEST(PanoramicPositions, EveryPairWithinTwoCentimetresOfRange) {
  ScratchDir dir;
  const ProcessResult r = run_process(
      VISIONPIPE_CLI,
      {"run", (fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "positions.yaml").string(), "--output",
       (dir / "out").string()},
      std::chrono::seconds(600));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto metrics = nlohmann::json::parse(read_text(dir / "out" / "metrics.json"));
  for (int pair = 0; pair < 4; ++pair) {
    const auto& m = metrics.at("pair" + std::to_string(pair) + "/evaluate");
    SCOPED_TRACE(pair);
    EXPECT_EQ(m.at("matched_count").get<double>(), 20) << "its own 20 positions";
    EXPECT_EQ(m.at("extra_count").get<double>(), 0);
    ASSERT_TRUE(m.at("rmse_distance_m").is_number());
    EXPECT_LT(m.at("rmse_distance_m").get<double>(), 0.02);
    EXPECT_LT(std::abs(m.at("mean_distance_error_mm").get<double>()), 10.0);
  }
}

// The circling's figures, checked alike for the renderer's boxes (trajectory.yaml) and the network's
// (trajectory-net.yaml). Run on frames 0-39, the first of the two identical circles (the figures
// of each circle are the same to the last digit), for the suite's time.
namespace {

struct TrajectoryBounds {
  double pair_rmse_mm;  // each pair's RMSE under this
};

void expect_circling_figures(const fs::path& pipeline, const TrajectoryBounds& bounds) {
  ScratchDir dir;
  const ProcessResult r = run_process(
      VISIONPIPE_CLI, {"run", pipeline.string(), "--output", (dir / "out").string(), "--frames", "40"},
      std::chrono::seconds(600));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = nlohmann::json::parse(read_text(dir / "out" / "metrics.json"));
  double best_pair = 1e9;
  for (int pair = 0; pair < 4; ++pair) {
    const auto& e = m.at("pair" + std::to_string(pair) + "/evaluate");
    EXPECT_GE(e.at("matched_count").get<double>(), 10) << pair;
    EXPECT_EQ(e.at("extra_count").get<double>(), 0) << pair;
    EXPECT_LT(e.at("rmse_mm").get<double>(), bounds.pair_rmse_mm) << pair;
    best_pair = std::min(best_pair, e.at("rmse_mm").get<double>());
  }
  const auto& fused = m.at("fused_error");
  const auto& tracked = m.at("track_error");
  EXPECT_EQ(fused.at("matched_count").get<double>(), 40);
  EXPECT_EQ(fused.at("extra_count").get<double>(), 0);
  EXPECT_GE(tracked.at("matched_count").get<double>(), 39);
  EXPECT_EQ(tracked.at("extra_count").get<double>(), 0) << "one track";
  EXPECT_LT(fused.at("rmse_mm").get<double>(), best_pair);
  EXPECT_LT(tracked.at("rmse_mm").get<double>(), fused.at("rmse_mm").get<double>());
  EXPECT_EQ(m.at("fuse").at("tracks_started_count").get<double>(), 1);
  EXPECT_GT(m.at("fuse").at("merged_count").get<double>(), 5) << "overlapping pairs fused";
  for (const char* node : {"fused_error", "track_error"}) {
    EXPECT_GT(m.at(node).at("mean_nees").get<double>(), 1.0) << node;
    EXPECT_LT(m.at(node).at("mean_nees").get<double>(), 6.0) << node;
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "top_view.png"));
}

}  // namespace

// pipelines/panoramic/trajectory.yaml: the target circling twice at 1.5 m. Measured RMSE over the
// 80 frames: each pair 23.6-24.1 mm (26 frames each), fused 20.3 mm (80 frames), tracked 14.6 mm
// (79 frames, one track), mean NEES 2.2-3.3. Bounds: each pair under 30 mm, fused under each pair's
// best, tracked under fused; one track for one target; NEES 1-6 (the covariance neither far too
// small nor too large).
TEST(PanoramicTrajectory, FusedAndTrackedBeatEveryPair) {
  expect_circling_figures(fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "trajectory.yaml", {30.0});
}

// pipelines/panoramic/trajectory-net.yaml: the same circling with the shipped network's boxes.
// Measured over the 80 frames with the network retrained on every panoramic target: each pair
// 26.8-30.5 mm (26 frames each, no false box), fused 20.4 mm, tracked 17.7 mm (one track), mean
// NEES 2.0 fused, 1.7 tracked, 2.0-2.7 per pair, with the network's 4 px box-centre sigma (at 3 px
// the tracker split at the pair III -> IV hand-over, frame 26; at the renderer's 1 px the NEES was
// 23-33). The first network, at 3 px: 29.0-29.9 / 21.3 / 19.0 mm.
// Bounds: each pair under 35 mm, and the same order and NEES range as with the renderer's boxes.
TEST(PanoramicTrajectoryNet, TheNetworksBoxesKeepTheFusedAndTrackedOrder) {
  expect_circling_figures(fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "trajectory-net.yaml", {35.0});
}

// The land -> water -> land run's figures per pair, alike for the renderer's boxes
// (land_underwater.yaml) and the network's (land_underwater-net.yaml). Run on frames 30-129, both
// crossings, to keep the suite short (the whole 160 frames: the README). The cameras are under
// water from frame 36 to 124; frame 36 is the one the pressure sensor reports late (under water,
// still rectified for air), frame 125 the surfacing one (counted in neither medium).
namespace {

constexpr int kAmphibiousFirst = 30, kAmphibiousFrames = 100, kLateDiveFrame = 36;

struct MediumFigures {
  int matched = 0;               // frames the pair found its target in (of kAmphibiousFrames)
  double air_rmse_mm = 0, water_rmse_mm = 0;
  double late_dive_error_mm = -1;  // frame 36's error, -1 when the pair found nothing there
  double worst_other_mm = 0;       // the largest error of every other frame
};

struct AmphibiousBounds {
  double air_rmse_mm, water_rmse_mm;  // each pair's RMSE in each medium under these
};

std::vector<MediumFigures> run_amphibious(const fs::path& pipeline) {
  ScratchDir dir;
  std::vector<std::string> args = {"run", pipeline.string(), "--output", (dir / "out").string(),
                                   "--set", "scene.first_frame=" + std::to_string(kAmphibiousFirst),
                                   "--set", "scene.frames=" + std::to_string(kAmphibiousFrames)};
  for (int pair = 0; pair < 4; ++pair)
    args.insert(args.end(), {"--set", "pair" + std::to_string(pair) + "/evaluate.per_frame_limit=100"});
  const ProcessResult r = run_process(VISIONPIPE_CLI, args, std::chrono::seconds(900));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  // The switches are the pressure's: the same whichever boxes the pairs take.
  const auto timing = nlohmann::json::parse(read_text(dir / "out" / "timing.json"));
  EXPECT_EQ(timing.at("profile_switch_count"), 2);
  const auto& down = timing.at("profile_switches").at(0);
  const auto& up = timing.at("profile_switches").at(1);
  EXPECT_EQ(down.at("to"), "underwater");
  EXPECT_EQ(down.at("timestamp_ns"), 3'600'000'000);
  EXPECT_EQ(up.at("to"), "land");
  EXPECT_LT(up.at("timestamp_ns").get<std::int64_t>(), 12'600'000'000) << "before frame 126, the first in air";
  EXPECT_GT(up.at("timestamp_ns").get<std::int64_t>(), 11'000'000'000) << "not before surfacing";
  const auto metrics = nlohmann::json::parse(read_text(dir / "out" / "metrics.json"));
  std::vector<MediumFigures> figures;
  for (int pair = 0; pair < 4; ++pair) {
    const auto& e = metrics.at("pair" + std::to_string(pair) + "/evaluate");
    MediumFigures f;
    f.matched = e.at("matched_count").get<int>();
    double land = 0, water = 0;
    int land_n = 0, water_n = 0;
    for (int frame = kAmphibiousFirst; frame < kAmphibiousFirst + kAmphibiousFrames; ++frame) {
      const std::string key = "frame" + std::to_string(frame - kAmphibiousFirst) + "_error_mm";
      if (!e.contains(key)) continue;
      const double error_mm = e.at(key).get<double>();
      if (frame == kLateDiveFrame) {
        f.late_dive_error_mm = error_mm;
        continue;
      }
      f.worst_other_mm = std::max(f.worst_other_mm, error_mm);
      if (frame > kLateDiveFrame && frame < 125)
        water += error_mm * error_mm, ++water_n;
      else if (frame < kLateDiveFrame || frame > 125)
        land += error_mm * error_mm, ++land_n;
    }
    f.air_rmse_mm = land_n > 0 ? std::sqrt(land / land_n) : 1e9;
    f.water_rmse_mm = water_n > 0 ? std::sqrt(water / water_n) : 1e9;
    std::cout << "[ figures  ] " << pipeline.filename().string() << " pair" << pair << ": " << f.matched << " of "
              << kAmphibiousFrames << " frames, RMSE in air " << f.air_rmse_mm << " mm (" << land_n
              << " frames), under water " << f.water_rmse_mm << " mm (" << water_n << "), frame 36 "
              << f.late_dive_error_mm << " mm, worst other " << f.worst_other_mm << " mm\n";
    figures.push_back(f);
  }
  return figures;
}

// Every frame of the window found in every pair, frame 36 over 150 mm and the only one over 50 mm,
// each medium's RMSE under its bound.
void expect_amphibious_figures(const fs::path& pipeline, const AmphibiousBounds& bounds) {
  const auto figures = run_amphibious(pipeline);
  ASSERT_EQ(figures.size(), 4u);
  for (int pair = 0; pair < 4; ++pair) {
    SCOPED_TRACE(pair);
    const MediumFigures& f = figures[pair];
    EXPECT_EQ(f.matched, kAmphibiousFrames);
    EXPECT_GT(f.late_dive_error_mm, 150) << "under water, rectified for air";
    EXPECT_LT(f.worst_other_mm, 50);
    EXPECT_LT(f.air_rmse_mm, bounds.air_rmse_mm);
    EXPECT_LT(f.water_rmse_mm, bounds.water_rmse_mm);
  }
}

}  // namespace

// pipelines/panoramic/land_underwater.yaml, land -> water -> land (share/scenes/
// panoramic_amphibious.yaml). Measured per pair on the whole run: in air RMSE 9.6-11.4 mm (max
// 19.7), under water 7.5-9.0 mm (max 17.4: the port's 266.6 px focal length resolves disparity
// 1.33 times finer), and one wrong frame, 36 (under water, still rectified for air: 284-396 mm),
// which alone lifts the whole run's rmse_distance_m to 0.024-0.032 m. Bounds: two switches (down
// at the 3.60 s reading, up before frame 126); every frame matched; the right frames' RMSE under
// 20 mm in each medium; frame 36 over 150 mm and the only frame over 50 mm.
TEST(PanoramicLandUnderwater, LandWaterLandSwitchesTwiceAndHoldsInBothMedia) {
  expect_amphibious_figures(fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "land_underwater.yaml",
                            {20.0, 20.0});
}

// pipelines/panoramic/land_underwater-net.yaml: the same run on the shipped network's boxes
// (stereo_pair_net.yaml; score >= 0.3 in air, >= 0.4 under water, set by the runtime profiles with
// the calibration). Measured per pair on the whole run: every one of the 160 frames found, none
// extra; in air RMSE 18.4-25.7 mm (max 37.4), under water 16.6-19.2 mm (max 34.3): about twice the
// renderer's boxes' (the network's box centre scatters by a few pixels); frame 36 as with the
// renderer's boxes (284-392 mm); on the window, frames 30-129, in air 12.9-22.4 mm (10 frames),
// under water 16.6-19.2 mm. Bounds: every frame of the window found in every pair, frame 36
// over 150 mm and the only one over 50 mm, RMSE under 35 mm in air and 30 mm under water (the
// first network, trained on the robot only: 1.6-2.3 m in air, its box on these grey spheres twice
// the target's).
TEST(PanoramicLandUnderwaterNet, TheNetworksBoxesHoldInAirAndUnderWater) {
  expect_amphibious_figures(fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "land_underwater-net.yaml",
                            {35.0, 30.0});
}

// The formation's figures, checked alike for the renderer's boxes (formation.yaml) and the
// network's (formation-net.yaml): all 40 frames, the displacement's and the distance's RMSE under
// the bounds, NEES 0.1-3.
namespace {

struct FormationBounds {
  double rmse_mm, rmse_distance_m;
};

void expect_formation_figures(const fs::path& pipeline, const FormationBounds& bounds) {
  ScratchDir dir;
  const ProcessResult r = run_process(VISIONPIPE_CLI, {"run", pipeline.string(), "--output", (dir / "out").string()},
                                      std::chrono::seconds(600));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = nlohmann::json::parse(read_text(dir / "out" / "metrics.json"));
  const auto& e = m.at("relative_error");
  EXPECT_EQ(e.at("matched_count").get<double>(), 40);
  EXPECT_EQ(m.at("formation").at("missing_count").get<double>(), 0);
  EXPECT_LT(e.at("rmse_mm").get<double>(), bounds.rmse_mm);
  EXPECT_LT(e.at("rmse_distance_m").get<double>(), bounds.rmse_distance_m);
  EXPECT_GT(e.at("mean_nees").get<double>(), 0.1);
  EXPECT_LT(e.at("mean_nees").get<double>(), 3.0);
  // The truth moves: 1.87 m apart at the start, 2.53 m at the end.
  EXPECT_NEAR(m.at("truth_formation").at("last_distance_m").get<double>(), 2.53, 0.01);
  std::cout << "[ figures  ] " << pipeline.filename().string() << ": displacement RMSE " << e.at("rmse_mm").get<double>()
            << " mm, distance " << e.at("rmse_distance_m").get<double>() << " m, NEES " << e.at("mean_nees").get<double>()
            << "\n";
}

}  // namespace

// pipelines/panoramic/formation.yaml: robot 1 (seen by pair II) from robot 0 (seen by pair I), 40
// frames. Measured: the displacement's RMSE 14.2 mm (each pair's position 9.7 / 10.6 mm: the two
// errors add, both mostly along each pair's own axis), the distance's 8.5 mm, mean NEES 0.35 (every
// frame within the 95 % bound: the summed covariance is as cautious as each pair's). Bounds: 40
// frames, displacement RMSE under 25 mm, distance RMSE under 15 mm, NEES 0.1-3.
TEST(PanoramicFormation, DisplacementBetweenRobotsInTwoPairs) {
  expect_formation_figures(fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "formation.yaml", {25.0, 0.015});
}

// pipelines/panoramic/formation-net.yaml: the formation on the shipped network's boxes. Measured
// (40 frames): the displacement's RMSE 23.7 mm (pairs I and II 18.6 / 16.5 mm, distance 10.1 /
// 10.9 mm), the distance's 14.7 mm, mean NEES 0.42 (every frame within the 95 % bound), no frame
// missed. Bounds: 40 frames, displacement RMSE under 35 mm, distance RMSE under 25 mm (the issue's
// goal is 50 mm), NEES 0.1-3.
TEST(PanoramicFormationNet, TheNetworksBoxesKeepTheDisplacement) {
  expect_formation_figures(fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "formation-net.yaml", {35.0, 0.025});
}

// The matcher variants side by side: `visionpipe compare` of positions.yaml (SGBM),
// positions-bm.yaml and positions-gc.yaml on pair I's 20 positions (--frames 20). Measured
// rmse_distance_m: SGBM 0.0107, BM 0.0080, GC 0.0220 m (graph cuts' whole-pixel labels: 1 px is
// 112 mm at 1.5 m; 0.0725 m with Birchfield-Tomasi, GC's default before issue 20). Bounds: every
// variant scores the 20 positions; SGBM and BM within 0.015 m, GC within the 0.05 m.
TEST(PanoramicMatchers, CompareRunsTheThreeMatchersOnTheSameFrames) {
  ScratchDir dir;
  const fs::path here = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic";
  const ProcessResult r = run_process(VISIONPIPE_CLI,
                                      {"compare", (here / "positions.yaml").string(), (here / "positions-bm.yaml").string(),
                                       (here / "positions-gc.yaml").string(), "--frames", "20", "--report",
                                       (dir / "report").string()},
                                      std::chrono::seconds(900));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(read_text(dir / "report" / "summary.json"));
  const std::string text = summary.dump();
  const auto rmse = [&](const std::string& run) {
    const auto metrics = nlohmann::json::parse(read_text(dir / "report" / "runs" / run / "metrics.json"));
    EXPECT_EQ(metrics.at("pair0/evaluate").at("matched_count").get<double>(), 20) << run;
    return metrics.at("pair0/evaluate").at("rmse_distance_m").get<double>();
  };
  const double sgbm = rmse("panoramic-positions"), bm = rmse("panoramic-positions-bm"), gc = rmse("panoramic-positions-gc");
  std::cout << "[ figures  ] pair I rmse_distance_m: SGBM " << sgbm << ", BM " << bm << ", GC " << gc << "\n";
  EXPECT_LT(sgbm, 0.015);
  EXPECT_LT(bm, 0.015);
  EXPECT_LT(gc, 0.05);
  EXPECT_NE(text.find("panoramic-positions-gc"), std::string::npos);
}

// The detector variants side by side: `visionpipe compare` of positions-net.yaml (the network),
// positions-hogcn.yaml (the HOG + Colour Names SVM) and positions-hsv.yaml (colour thresholds) on
// pair I's first 10 positions (--frames 10: the SVM takes about 0.9 s a camera and frame).
// Measured over all 80 frames, pair I: network 0.0092 m (20 of 20), HOG + CN 0.0102 m (20 of 20), HSV 0.0118 m
// (20 of 20; pairs II and III lose 5 and 12 of their 20 to the thresholds). Bounds: each
// detector boxes at least 9 of the 10 and no extra robot, and each stays within the issue's
// 0.05 m; the report names the three runs.
TEST(PanoramicDetectors, CompareRunsTheThreeDetectorsOnTheSameFrames) {
  ScratchDir dir;
  const fs::path here = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic";
  const ProcessResult r = run_process(VISIONPIPE_CLI,
                                      {"compare", (here / "positions-net.yaml").string(),
                                       (here / "positions-hogcn.yaml").string(), (here / "positions-hsv.yaml").string(),
                                       "--frames", "10", "--report", (dir / "report").string()},
                                      std::chrono::seconds(900));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = nlohmann::json::parse(read_text(dir / "report" / "summary.json")).dump();
  for (const std::string run : {"panoramic-positions-net", "panoramic-positions-hogcn", "panoramic-positions-hsv"}) {
    const auto metrics = nlohmann::json::parse(read_text(dir / "report" / "runs" / run / "metrics.json"));
    const auto& pair0 = metrics.at("pair0/evaluate");
    std::cout << "[ figures  ] " << run << " pair I, 10 positions: rmse_distance_m "
              << pair0.at("rmse_distance_m").get<double>() << ", matched " << pair0.at("matched_count").get<double>()
              << ", extra " << pair0.at("extra_count").get<double>() << "\n";
    EXPECT_GE(pair0.at("matched_count").get<double>(), 9) << run;
    EXPECT_EQ(pair0.at("extra_count").get<double>(), 0) << run;
    EXPECT_LT(pair0.at("rmse_distance_m").get<double>(), 0.05) << run;
    EXPECT_NE(text.find(run), std::string::npos) << run;
  }
}

// pipelines/panoramic/positions-net.yaml: the paper's experiment with the shipped detector
// network's boxes (stereo_pair_net.yaml: detect.dnn, share/models/panoramic-robot-net.onnx, score
// >= 0.3) instead of the renderer's, on pairs I and II (frames 0-39, for the suite's time). Measured
// over all 80 frames (the network retrained on every panoramic target): rmse_distance_m 0.0092 /
// 0.0101 / 0.0122 / 0.0143 m (the robot-only network: 0.0094 / 0.0099 / 0.0112 / 0.0134), 20 of the 20 positions
// found in every pair, no false box. Bounds: at least 19 of 20 found in each pair, none extra, RMSE
// under 0.02 m (the goal is 0.05 m).
TEST(PanoramicPositionsNet, TheNetworksBoxesKeepEveryPairWithinTwoCentimetres) {
  ScratchDir dir;
  const ProcessResult r = run_process(
      VISIONPIPE_CLI,
      {"run", (fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "positions-net.yaml").string(), "--output",
       (dir / "out").string(), "--set", "scene.frames=40"},
      std::chrono::seconds(900));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto metrics = nlohmann::json::parse(read_text(dir / "out" / "metrics.json"));
  for (int pair = 0; pair < 2; ++pair) {
    SCOPED_TRACE(pair);
    const auto& m = metrics.at("pair" + std::to_string(pair) + "/evaluate");
    EXPECT_GE(m.at("matched_count").get<double>(), 19);
    EXPECT_EQ(m.at("extra_count").get<double>(), 0);
    ASSERT_TRUE(m.at("rmse_distance_m").is_number());
    EXPECT_LT(m.at("rmse_distance_m").get<double>(), 0.02);
  }
}
