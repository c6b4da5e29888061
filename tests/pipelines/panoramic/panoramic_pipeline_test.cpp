// pipelines/panoramic/pairs.yaml through the visionpipe CLI: four subgraph instances (one per
// stereo pair of the eight-camera rig), each target moved from the pair's frame into the robot's
// body frame through the frame tree (pairs.yaml's `frames:` block, geometry.transform) and
// evaluated against sim.scene's body-frame truth. On four_targets.yaml (the rig's geometry, one
// 300 mm sphere in front of each pair at 1.4, 1.5, 1.6, 1.7 m from its left camera, two frames),
// measured: 16.6, 11.9, 2.8, 22.9 mm mean error, every target found: the same as in each pair's
// camera frame before the frame tree, as it must be (a rigid transform keeps distances), while one
// wrong yaw in the block would put a target metres off.
// The bound per pair is 0.35 px of disparity at the target's depth (dZ = Z^2 / (f B) dd, f = 200 px,
// B = 0.1 m: 34 mm at 1.4 m, 51 mm at 1.7 m): SGBM's sub-pixel median on a textured sphere is
// within about 0.2 px here, while a pair wired to another pair's images, truth id or pose misses its
// target.
#include <gtest/gtest.h>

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

}  // namespace
