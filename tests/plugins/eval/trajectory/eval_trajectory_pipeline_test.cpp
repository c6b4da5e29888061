// eval.trajectory in a timed pipeline: the truth at another rate than the estimate, interpolated by
// the executor to each estimate's timestamp (the contract's default policy).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "../../stage_test_support.hpp"

using vp_test::ScratchDir;

namespace {

// One tiny camera on a rig circling at 1.2 m once per 20 s, `fps` frames per second for 1 s.
std::string circling_scene(int fps) {
  return "fps: " + std::to_string(fps) + "\nframes: " + std::to_string(fps + 1) +
         "\nrig:\n  trajectory: {type: circle, center: [0, 0, 0], radius: 1.2, period_s: 20, facing: center}\n"
         "  cameras:\n    - {name: c, intrinsics: {fx: 4, fy: 4, cx: 1.5, cy: 1.5, width: 4, height: 4}}\n";
}

}  // namespace

// The estimate is the exact pose at 20 Hz, the truth the exact pose at 50 Hz. Every second estimate
// (0, 100, 200 ms ...) has a truth packet at its own timestamp: error 0. The others (50, 150 ms ...)
// fall midway between two truths 20 ms apart; the interpolated position lies on their chord, off the
// arc by the sagitta r (1 - cos(w 10 ms)) = 1.2 (1 - cos(0.00314)) = 5.92e-6 m. (Nearest would give
// the 10 ms arc, 3.8 mm.)
TEST(EvalTrajectoryPipeline, TruthAtAnotherRateIsInterpolated) {
  ScratchDir dir;
  vp_test::write_text(dir / "estimate.yaml", circling_scene(20));
  vp_test::write_text(dir / "truth.yaml", circling_scene(50));
  vp_test::write_text(dir / "p.yaml",
                      "name: interpolated-truth\nnodes:\n"
                      "  - {id: estimated, stage: sim.scene, params: {scene: estimate.yaml}}\n"
                      "  - {id: true, stage: sim.scene, params: {scene: truth.yaml}}\n"
                      "  - id: ate\n    stage: eval.trajectory\n    params: {alignment: none}\n"
                      "    inputs: {estimate: estimated.rig_pose, truth: true.rig_pose}\n");
  const std::string command = std::string(VISIONPIPE_CLI) + " run " + (dir / "p.yaml").string() + " --output " +
                              (dir / "out").string() + " --plugin-path " + VISIONPIPE_PLUGIN_DIR + " > " +
                              (dir / "log").string() + " 2>&1 < /dev/null";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << vp_test::read_text(dir / "log");
  const auto m = nlohmann::json::parse(vp_test::read_text(dir / "out" / "metrics.json"))["ate"];
  EXPECT_EQ(m["matched_count"], 21);
  EXPECT_EQ(m["truth_unmatched_count"], 0);
  const double sagitta = 1.2 * (1 - std::cos(2 * M_PI / 20 * 0.010));
  EXPECT_NEAR(m["ate_max_m"].get<double>(), sagitta, 1e-8);
  EXPECT_NEAR(m["ate_min_m"].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(m["ate_median_m"].get<double>(), 0.0, 1e-12) << "11 of the 21 estimates have a truth of their own";
  EXPECT_LT(m["ate_rot_max_deg"].get<double>(), 1e-6) << "slerp about one axis is exact";
}
