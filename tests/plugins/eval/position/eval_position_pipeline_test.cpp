// eval.position in a timed pipeline, its truth matched by timestamp (policy nearest, overridden in
// the pipeline): estimates at 20 Hz from one sim.scene, truth at 50 Hz from another showing the same
// ball circling (1 m radius, once per 20 s) before a still camera, through the CLI.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "../../stage_test_support.hpp"

using vp_test::ScratchDir;

namespace {

// A still camera and a ball circling 3 m away (1 m radius, once per 20 s); `fps` frames over 1 s.
std::string moving_ball_scene(int fps) {
  return "fps: " + std::to_string(fps) + "\nframes: " + std::to_string(fps + 1) +
         "\nrig:\n  cameras:\n    - {name: c, intrinsics: {fx: 4, fy: 4, cx: 1.5, cy: 1.5, width: 4, height: 4}}\n"
         "objects:\n  - name: ball\n    type: sphere\n    radius: 0.02\n"
         "    trajectory: {type: circle, center: [3, 0, 0], radius: 1, period_s: 20}\n";
}

std::string run(const ScratchDir& dir, const std::string& truth_input) {
  vp_test::write_text(dir / "p.yaml",
                      "name: position-by-time\nnodes:\n"
                      "  - {id: estimated, stage: sim.scene, params: {scene: estimate.yaml}}\n"
                      "  - {id: true, stage: sim.scene, params: {scene: truth.yaml}}\n"
                      "  - id: evaluate\n    stage: eval.position\n"
                      "    inputs: {estimate: estimated.positions.0, truth: " + truth_input + "}\n");
  const std::string command = std::string(VISIONPIPE_CLI) + " run " + (dir / "p.yaml").string() + " --output " +
                              (dir / "out").string() + " --plugin-path " + VISIONPIPE_PLUGIN_DIR + " > " +
                              (dir / "log").string() + " 2>&1 < /dev/null";
  const int status = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << vp_test::read_text(dir / "log");
  return vp_test::read_text(dir / "log");
}

}  // namespace

// Estimates at 0, 50, 100 ... 1000 ms; truth at 0, 20, 40 ... 1000 ms. Within 1 ms only the estimates
// at multiples of 100 ms have a truth (11 of 21), and those are exact; the other 10 are counted as
// unmatched and warned about, not scored against a wrong truth.
TEST(EvalPositionPipeline, TruthIsMatchedByTimestampWithinTheTolerance) {
  ScratchDir dir;
  vp_test::write_text(dir / "estimate.yaml", moving_ball_scene(20));
  vp_test::write_text(dir / "truth.yaml", moving_ball_scene(50));
  const std::string log = run(dir, "{from: true.positions.0, policy: nearest, tolerance_ms: 1}");
  const auto m = nlohmann::json::parse(vp_test::read_text(dir / "out" / "metrics.json"))["evaluate"];
  EXPECT_EQ(m["truth_matched_count"], 11);
  EXPECT_EQ(m["truth_unmatched_count"], 10);
  EXPECT_NEAR(m["max_error_mm"].get<double>(), 0.0, 1e-9);
  EXPECT_NE(log.find("input 'truth' (nearest 1 ms): 10 calls found no packet to match (11 matched)"), std::string::npos)
      << log;
}

// Within 10 ms every estimate has a truth; at 50, 150 ... ms the truths at -10 ms and +10 ms are
// equally near and the earlier one is taken: the ball was 10 ms back along its circle then, a chord
// of 2 r sin(w 10 ms / 2) = 3.1416 mm.
TEST(EvalPositionPipeline, NearestTiesGoToTheEarlierTruth) {
  ScratchDir dir;
  vp_test::write_text(dir / "estimate.yaml", moving_ball_scene(20));
  vp_test::write_text(dir / "truth.yaml", moving_ball_scene(50));
  run(dir, "{from: true.positions.0, policy: nearest, tolerance_ms: 10}");
  const auto m = nlohmann::json::parse(vp_test::read_text(dir / "out" / "metrics.json"))["evaluate"];
  EXPECT_EQ(m["truth_matched_count"], 21);
  EXPECT_EQ(m["truth_unmatched_count"], 0);
  const double chord_mm = 2000.0 * std::sin(2 * M_PI / 20 * 0.010 / 2);
  EXPECT_NEAR(m["max_error_mm"].get<double>(), chord_mm, 1e-6);
  EXPECT_NEAR(m["min_error_mm"].get<double>(), 0.0, 1e-9) << "11 of the 21 estimates have a truth of their own";
}
