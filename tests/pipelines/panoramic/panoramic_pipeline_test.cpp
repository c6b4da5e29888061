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
  EXPECT_NE(r.out.find("ok, 29 nodes"), std::string::npos) << r.out;  // the scene and 4 x 7
  // `graph` draws each instance as a cluster of its nodes.
  const ProcessResult graph = run_process(
      VISIONPIPE_CLI, {"graph", (fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "pairs.yaml").string()},
      std::chrono::seconds(60));
  ASSERT_EQ(graph.exit_code, 0) << graph.err;
  EXPECT_NE(graph.out.find("subgraph \"cluster_pair2\" {\n    label=\"pair2\"; style=dashed;\n    \"pair2/rectify\""),
            std::string::npos)
      << graph.out;
}

// pipelines/panoramic/land_underwater.yaml at the dive (share/scenes/panoramic_amphibious.yaml's
// frames 33-38: the cameras go under the surface at 3.5 s, between frames 35 and 36). The scene's
// pressure stream (25 Hz) first exceeds 1.02 bar with the reading stamped 3.60 s, so frames 33-36
// are rectified with the land calibration and 37-38 with the flat port's. Frame 36 is under water
// with the land calibration: the one wrong frame, every pair's error there 284-396 mm (measured);
// the others are right: 0.8-15.6 mm. Bounds: right frames under 30 mm (0.35 px of disparity at
// 1.9 m, the farthest target: 0.35 * 1.9^2 / (200 * 0.1) = 63 mm is the pairs' tolerance in air,
// half of it holds here), the wrong one over 150 mm; the same switch and errors on one thread.
TEST(PanoramicLandUnderwaterPipeline, ThePressureStreamSwitchesTheCalibrationAtTheDive) {
  ScratchDir dir;
  const fs::path pipeline = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "land_underwater.yaml";
  const auto run = [&](const std::string& name, const std::string& threads) {
    const ProcessResult r =
        run_process(VISIONPIPE_CLI,
                    {"run", pipeline.string(), "--threads", threads, "--output", (dir / name).string(), "--set",
                     "scene.first_frame=33", "--set", "scene.frames=6"},
                    std::chrono::seconds(600));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r;
  };
  const ProcessResult dive = run("dive", "2");
  run("dive1", "1");
  const auto timing = nlohmann::json::parse(read_text(dir / "dive" / "timing.json"));
  ASSERT_EQ(timing.at("profile_switch_count"), 1);
  const auto& change = timing.at("profile_switches").at(0);
  EXPECT_EQ(change.at("from"), "land");
  EXPECT_EQ(change.at("to"), "underwater");
  EXPECT_EQ(change.at("timestamp_ns"), 3'600'000'000) << "the reading at 3.60 s";
  EXPECT_GT(change.at("reading").get<double>(), 1.02);
  EXPECT_NE(dive.err.find("profile 'land' -> 'underwater'"), std::string::npos) << dive.err;
  const auto metrics = nlohmann::json::parse(read_text(dir / "dive" / "metrics.json"));
  const auto one_thread = nlohmann::json::parse(read_text(dir / "dive1" / "metrics.json"));
  for (int pair = 0; pair < 4; ++pair) {
    SCOPED_TRACE(pair);
    const std::string node = "pair" + std::to_string(pair) + "/evaluate";
    const auto& e = metrics.at(node);
    EXPECT_EQ(e.at("matched_count"), 6);
    for (int frame = 0; frame < 6; ++frame) {
      const double error_mm = e.at("frame" + std::to_string(frame) + "_error_mm").get<double>();
      if (frame == 3)
        EXPECT_GT(error_mm, 150) << "scene frame 36: under water, rectified for air";
      else
        EXPECT_LT(error_mm, 30) << "scene frame " << 33 + frame;
    }
    EXPECT_EQ(one_thread.at(node), e);
  }
  EXPECT_EQ(nlohmann::json::parse(read_text(dir / "dive1" / "timing.json")).at("profile_switches"),
            timing.at("profile_switches"));
}

TEST(PanoramicLandUnderwaterPipeline, TheShippedPipelineValidatesEveryProfile) {
  const fs::path pipeline = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "land_underwater.yaml";
  const ProcessResult r = run_process(VISIONPIPE_CLI, {"validate", pipeline.string()}, std::chrono::seconds(60));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("ok, 29 nodes"), std::string::npos) << r.out;  // pairs.yaml's: the scene and 4 x 7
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
