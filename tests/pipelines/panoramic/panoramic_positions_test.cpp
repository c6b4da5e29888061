// pipelines/panoramic/positions.yaml through the visionpipe CLI: the panoramic paper's binocular
// experiment, 20 random positions 1.5 m in front of each pair. Measured rmse_distance_m (Eq. 9):
// 0.0107, 0.0101, 0.0111, 0.0127 m for pairs I-IV (the paper: 0.145-0.194 m; the goal:
// 0.05 m). Bounds: every pair scores its 20 positions and no other, RMSE under 0.02 m, the signed
// range bias within 10 mm (measured -5.5 to +1.9 mm). Also the circling (trajectory.yaml), the
// land -> water -> land run (land_underwater.yaml) and the formation (formation.yaml).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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
// Measured over the 80 frames: each pair 29.0-29.9 mm (26 frames each, no false box), fused 21.3 mm,
// tracked 19.0 mm (one track), mean NEES 2.8-3.0 fused and tracked (3.3-4.1 per pair, with the
// network's 3 px box-centre sigma; at the renderer's 1 px it was 23-33 and the tracker split).
// Bounds: each pair under 35 mm, and the same order and NEES range as with the renderer's boxes.
TEST(PanoramicTrajectoryNet, TheNetworksBoxesKeepTheFusedAndTrackedOrder) {
  expect_circling_figures(fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "trajectory-net.yaml", {35.0});
}

// pipelines/panoramic/land_underwater.yaml, land -> water -> land (share/scenes/
// panoramic_amphibious.yaml; the cameras are under water from frame 36 to 124). Run on frames
// 30-129, both crossings, to keep the suite short (the whole 160 frames: the README). Measured per
// pair on the whole run: in air RMSE 9.6-11.4 mm (max 19.7), under water 7.5-9.0 mm (max 17.4: the
// port's 266.6 px focal length resolves disparity 1.33 times finer), and one wrong frame, 36
// (under water, still rectified for air: 284-396 mm), which alone lifts the whole run's
// rmse_distance_m to 0.024-0.032 m. Bounds: two switches (down at the 3.60 s reading, up before
// frame 126); the right frames' RMSE under 20 mm in each medium; frame 36 over 150 mm and the
// only frame over 50 mm.
TEST(PanoramicLandUnderwater, LandWaterLandSwitchesTwiceAndHoldsInBothMedia) {
  ScratchDir dir;
  std::vector<std::string> args = {
      "run", (fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "land_underwater.yaml").string(),
      "--output", (dir / "out").string(), "--set", "scene.first_frame=30", "--set", "scene.frames=100"};
  constexpr int kFirst = 30, kFrames = 100;
  for (int pair = 0; pair < 4; ++pair)
    args.insert(args.end(), {"--set", "pair" + std::to_string(pair) + "/evaluate.per_frame_limit=100"});
  const ProcessResult r = run_process(VISIONPIPE_CLI, args, std::chrono::seconds(900));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto timing = nlohmann::json::parse(read_text(dir / "out" / "timing.json"));
  ASSERT_EQ(timing.at("profile_switch_count"), 2);
  const auto& down = timing.at("profile_switches").at(0);
  const auto& up = timing.at("profile_switches").at(1);
  EXPECT_EQ(down.at("to"), "underwater");
  EXPECT_EQ(down.at("timestamp_ns"), 3'600'000'000);
  EXPECT_EQ(up.at("to"), "land");
  EXPECT_LT(up.at("timestamp_ns").get<std::int64_t>(), 12'600'000'000) << "before frame 126, the first in air";
  EXPECT_GT(up.at("timestamp_ns").get<std::int64_t>(), 11'000'000'000) << "not before surfacing";
  const auto metrics = nlohmann::json::parse(read_text(dir / "out" / "metrics.json"));
  for (int pair = 0; pair < 4; ++pair) {
    SCOPED_TRACE(pair);
    const auto& e = metrics.at("pair" + std::to_string(pair) + "/evaluate");
    ASSERT_EQ(e.at("matched_count"), kFrames);
    double land = 0, water = 0;
    int land_n = 0, water_n = 0;
    for (int frame = kFirst; frame < kFirst + kFrames; ++frame) {
      const double error_mm = e.at("frame" + std::to_string(frame - kFirst) + "_error_mm").get<double>();
      if (frame == 36) {
        EXPECT_GT(error_mm, 150) << "under water, rectified for air";
        continue;
      }
      EXPECT_LT(error_mm, 50) << "frame " << frame;
      if (frame > 36 && frame < 125)
        water += error_mm * error_mm, ++water_n;
      else if (frame < 36 || frame > 125)
        land += error_mm * error_mm, ++land_n;
    }
    EXPECT_LT(std::sqrt(land / land_n), 20.0);
    EXPECT_LT(std::sqrt(water / water_n), 20.0);
    std::cout << "[ figures  ] land_underwater pair" << pair << ": RMSE in air " << std::sqrt(land / land_n)
              << " mm, under water " << std::sqrt(water / water_n) << " mm, frame 36 "
              << e.at("frame" + std::to_string(36 - kFirst) + "_error_mm").get<double>() << " mm\n";
  }
}

// pipelines/panoramic/formation.yaml: robot 1 (seen by pair II) from robot 0 (seen by pair I), 40
// frames. Measured: the displacement's RMSE 14.2 mm (each pair's position 9.7 / 10.6 mm: the two
// errors add, both mostly along each pair's own axis), the distance's 8.5 mm, mean NEES 0.35 (every
// frame within the 95 % bound: the summed covariance is as cautious as each pair's). Bounds: 40
// frames, displacement RMSE under 25 mm, distance RMSE under 15 mm, NEES 0.1-3.
TEST(PanoramicFormation, DisplacementBetweenRobotsInTwoPairs) {
  ScratchDir dir;
  const ProcessResult r = run_process(
      VISIONPIPE_CLI,
      {"run", (fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "formation.yaml").string(), "--output",
       (dir / "out").string()},
      std::chrono::seconds(600));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = nlohmann::json::parse(read_text(dir / "out" / "metrics.json"));
  const auto& e = m.at("relative_error");
  EXPECT_EQ(e.at("matched_count").get<double>(), 40);
  EXPECT_EQ(m.at("formation").at("missing_count").get<double>(), 0);
  EXPECT_LT(e.at("rmse_mm").get<double>(), 25.0);
  EXPECT_LT(e.at("rmse_distance_m").get<double>(), 0.015);
  EXPECT_GT(e.at("mean_nees").get<double>(), 0.1);
  EXPECT_LT(e.at("mean_nees").get<double>(), 3.0);
  // The truth moves: 1.87 m apart at the start, 2.53 m at the end.
  EXPECT_NEAR(m.at("truth_formation").at("last_distance_m").get<double>(), 2.53, 0.01);
}

// The matcher variants side by side: `visionpipe compare` of positions.yaml (SGBM),
// positions-bm.yaml and positions-gc.yaml on pair I's 20 positions (--frames 20). Measured
// rmse_distance_m: SGBM 0.0107, BM 0.0080, GC 0.0320 m (graph cuts' whole-pixel labels: 1 px is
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

// pipelines/panoramic/positions-net.yaml: the paper's experiment with the shipped detector
// network's boxes (stereo_pair_net.yaml: detect.dnn, share/models/panoramic-robot-net.onnx, score
// >= 0.3) instead of the renderer's, on pairs I and II (frames 0-39, for the suite's time). Measured
// over all 80 frames: rmse_distance_m 0.0094 / 0.0099 / 0.0112 / 0.0134 m, 20 of the 20 positions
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
