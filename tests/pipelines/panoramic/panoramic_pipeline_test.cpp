// pipelines/panoramic/pairs.yaml through the visionpipe CLI: four subgraph instances (one per
// stereo pair of the eight-camera rig), each target moved from the pair's frame into the robot's
// body frame through the frame tree (pairs.yaml's `frames:` block, geometry.transform) and
// evaluated against sim.scene's body-frame truth. On four_targets.yaml (the rig's geometry, one
// 300 mm sphere in front of each pair at 1.4, 1.5, 1.6, 1.7 m from its left camera, two frames),
// measured: 17.5, 12.7, 2.8, 23.4 mm mean error, every target found: the same as in each pair's
// camera frame before the frame tree, as it must be (a rigid transform keeps distances), while one
// wrong yaw in the block would put a target metres off.
// The bound per pair is 0.35 px of disparity at the target's depth (dZ = Z^2 / (f B) dd, f = 200 px,
// B = 0.1 m: 34 mm at 1.4 m, 51 mm at 1.7 m): SGBM's sub-pixel median on a textured sphere is
// within about 0.2 px here, while a pair wired to another pair's images, truth id or pose misses its
// target.
#include <gtest/gtest.h>

#include <iostream>

#include <nlohmann/json.hpp>

#include "../../core/cli/process.hpp"
#include "../../plugins/stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::cli_test::ProcessResult;
using visionpipe::cli_test::run_process;

const fs::path kHere = fs::path(VISIONPIPE_SOURCE_DIR) / "tests" / "pipelines" / "panoramic";

TEST(PanoramicPairsPipeline, EveryPairInstanceFindsItsTargetWithinItsDisparityBound) {
  ScratchDir dir;
  const ProcessResult r = run_process(VISIONPIPE_CLI,
                                      {"run", (kHere / "four_targets_pairs.yaml").string(), "--output",
                                       (dir / "out").string()},
                                      std::chrono::seconds(300));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto metrics = nlohmann::json::parse(read_text(dir / "out" / "metrics.json"));
  for (int pair = 0; pair < 4; ++pair) {
    const std::string id = "pair" + std::to_string(pair) + "/evaluate";
    ASSERT_TRUE(metrics.contains(id)) << "instance node " << id;
    const auto& m = metrics.at(id);
    EXPECT_EQ(m.at("matched_count"), 2) << id;
    EXPECT_EQ(m.at("missed_count"), 0) << id;
    EXPECT_EQ(m.at("extra_count"), 0) << id;
    const double z = 1.4 + 0.1 * pair;
    const double bound_mm = 0.35 * z * z / (200 * 0.1) * 1000;
    ASSERT_TRUE(m.at("mean_error_mm").is_number()) << id;
    EXPECT_LT(m.at("mean_error_mm").get<double>(), bound_mm) << id;
    // Every triangulated point went through the frame tree.
    EXPECT_EQ(metrics.at("pair" + std::to_string(pair) + "/to_body").at("points_count"), 2) << id;
  }
  // The timing table names the instances' nodes.
  EXPECT_NE(r.out.find("pair3/match"), std::string::npos) << r.out;
}

// pairs-side-by-side.yaml: each pair's views joined into one frame and split again (the paper's
// preprocessing) give every pair the same figures as pairs.yaml, to the last digit.
TEST(PanoramicPairsPipeline, SideBySideFramesSplitGiveTheSameFigures) {
  ScratchDir dir;
  for (const char* name : {"four_targets_pairs.yaml", "four_targets_side_by_side.yaml"}) {
    const ProcessResult r = run_process(VISIONPIPE_CLI, {"run", (kHere / name).string(), "--output", (dir / name).string()},
                                        std::chrono::seconds(300));
    ASSERT_EQ(r.exit_code, 0) << name << r.err;
  }
  const auto direct = nlohmann::json::parse(read_text(dir / "four_targets_pairs.yaml" / "metrics.json"));
  const auto split = nlohmann::json::parse(read_text(dir / "four_targets_side_by_side.yaml" / "metrics.json"));
  for (int pair = 0; pair < 4; ++pair) {
    const std::string id = "pair" + std::to_string(pair) + "/evaluate";
    EXPECT_EQ(split.at(id), direct.at(id)) << id;
    EXPECT_EQ(split.at(id).at("matched_count"), 2) << id;
  }
}

TEST(PanoramicPairsPipeline, TheShippedPipelineValidates) {
  const ProcessResult r = run_process(
      VISIONPIPE_CLI,
      {"validate", (fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "pairs.yaml").string()},
      std::chrono::seconds(60));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ok, 21 nodes"), std::string::npos) << r.out;
  // `graph` draws each instance as a cluster of its nodes.
  const ProcessResult graph = run_process(
      VISIONPIPE_CLI, {"graph", (fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "pairs.yaml").string()},
      std::chrono::seconds(60));
  ASSERT_EQ(graph.exit_code, 0) << graph.err;
  EXPECT_NE(graph.out.find("subgraph \"cluster_pair2\" {\n    label=\"pair2\"; style=dashed;\n    \"pair2/calibration\""),
            std::string::npos)
      << graph.out;
}

// pipelines/panoramic/land_underwater.yaml: pairs.yaml with a pressure reading that selects the
// land or underwater profile. On four_targets.yaml (two frames) the pressure is set to cross at
// frame 0 (a step to 1.2 bar), so frame 1 is triangulated with the underwater calibration (f = 266.6 px instead of
// 200 px: every depth 1.333 times too far, about 0.45 m at 1.4 m); kept at 1.0 bar, no switch and
// pair0's error is its land error. Measured: 17.5 mm on land; 17.6 mm (frame 0) and 403 mm
// (frame 1) with the switch.
TEST(PanoramicLandUnderwaterPipeline, ThePressureSwitchesTheCalibrationTheTriangulationUses) {
  ScratchDir dir;
  const fs::path pipeline = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "land_underwater.yaml";
  const auto run = [&](const std::string& name, const std::string& start_bar, const std::string& end_bar,
                       const std::string& threads = "2") {
    const ProcessResult r = run_process(
        VISIONPIPE_CLI,
        {"run", pipeline.string(), "--threads", threads, "--output", (dir / name).string(), "--set",
         "scene.scene=" + (kHere / "four_targets.yaml").string(), "--set", "pressure.count=2", "--set",
         "pressure.change_frame=0", "--set", "pressure.ramp_frames=0", "--set", "pressure.start=" + start_bar,
         "--set", "pressure.end=" + end_bar},
        std::chrono::seconds(300));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r;
  };
  const ProcessResult land = run("land", "1.0", "1.0");  // 4 sigma of noise under the threshold
  const ProcessResult dive = run("dive", "1.0", "1.2");
  run("dive1", "1.0", "1.2", "1");  // a timed pipeline: the same switch and errors on one thread
  const auto land_timing = nlohmann::json::parse(read_text(dir / "land" / "timing.json"));
  const auto dive_timing = nlohmann::json::parse(read_text(dir / "dive" / "timing.json"));
  EXPECT_EQ(land_timing.at("profile_switch_count"), 0);
  ASSERT_EQ(dive_timing.at("profile_switch_count"), 1);
  const auto& change = dive_timing.at("profile_switches").at(0);
  EXPECT_EQ(change.at("frame"), 0);
  EXPECT_EQ(change.at("from"), "land");
  EXPECT_EQ(change.at("to"), "underwater");
  EXPECT_GT(change.at("reading").get<double>(), 1.02);
  EXPECT_NE(dive.out.find("profiles: started in 'land'; 1 switch: frame 0 land -> underwater"), std::string::npos)
      << dive.out;
  EXPECT_NE(dive.err.find("profile 'land' -> 'underwater'"), std::string::npos) << dive.err;
  const auto error_mm = [&](const std::string& name) {
    const auto metrics = nlohmann::json::parse(read_text(dir / name / "metrics.json"));
    EXPECT_EQ(metrics.at("pair0/evaluate").at("matched_count"), 2) << name;
    return metrics.at("pair0/evaluate").at("mean_error_mm").get<double>();
  };
  const double land_mm = error_mm("land"), dive_mm = error_mm("dive");
  const double bound_mm = 0.35 * 1.4 * 1.4 / (200 * 0.1) * 1000;  // 0.35 px of disparity at 1.4 m
  EXPECT_LT(land_mm, bound_mm) << "the land calibration is the scene's";
  const auto dive_metrics = nlohmann::json::parse(read_text(dir / "dive" / "metrics.json")).at("pair0/evaluate");
  const double frame0_mm = dive_metrics.at("frame0_error_mm"), frame1_mm = dive_metrics.at("frame1_error_mm");
  EXPECT_LT(frame0_mm, bound_mm) << "frame 0 is before the switch: land";
  // Frame 1 is about 1.4 m * 0.333 too far.
  EXPECT_GT(frame1_mm, 350) << "frame 1 used the underwater calibration";
  EXPECT_LT(frame1_mm, 600);
  EXPECT_GT(dive_mm, land_mm);
  const auto one_thread = nlohmann::json::parse(read_text(dir / "dive1" / "metrics.json")).at("pair0/evaluate");
  EXPECT_EQ(one_thread.at("frame1_error_mm"), dive_metrics.at("frame1_error_mm"));
  EXPECT_EQ(nlohmann::json::parse(read_text(dir / "dive1" / "timing.json")).at("profile_switches"),
            dive_timing.at("profile_switches"));
  std::cout << "[ figures  ] land_underwater on four_targets: pair0 mean error " << land_mm << " mm on land; "
            << "with the switch after frame 0: frame 0 " << frame0_mm << " mm, frame 1 " << frame1_mm << " mm\n";
}

TEST(PanoramicLandUnderwaterPipeline, TheShippedPipelineValidatesEveryProfile) {
  const fs::path pipeline = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "land_underwater.yaml";
  const ProcessResult r = run_process(VISIONPIPE_CLI, {"validate", pipeline.string()}, std::chrono::seconds(60));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ok, 22 nodes"), std::string::npos) << r.out;  // pairs.yaml's 21 and the pressure
  // A derived file adds a non-reconfigurable setting to the underwater profile (profiles merge).
  ScratchDir dir;
  write_text(dir / "bad.yaml", "extends: " + pipeline.string() +
                                   "\nprofiles:\n  underwater:\n    pair3/match.num_disparities: 64\n");
  const ProcessResult bad = run_process(VISIONPIPE_CLI, {"validate", (dir / "bad.yaml").string()},
                                        std::chrono::seconds(60));
  EXPECT_EQ(bad.exit_code, 1) << bad.out << bad.err;
  EXPECT_NE((bad.out + bad.err)
                .find("bad.yaml:4:5: error: node 'pair3/match', key 'num_disparities': profile 'underwater': parameter "
                      "'num_disparities' of stage stereo.sgbm is not reconfigurable"),
            std::string::npos)
      << bad.out << bad.err;
}

}  // namespace
