// geometry.transform on a dynamic chain, through the CLI: a camera on a moving robot (cam -> cam_view
// -> body static, from the pipeline's frames block), the robot's pose body -> world from a TUM file
// at 4 Hz while the camera runs at 10 Hz, interpolated at each image's timestamp; the result
// against sim.scene's world-frame truth. The robot moves 1 m along x and 0.5 m along y and turns
// 30 deg in 1 s, linearly: linear translation and slerp between two poses are exact for that
// motion, so the interpolated chain must reproduce the truth to rounding. With `latest` instead the
// pose is up to 200 ms old, and the error shows it.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "../stage_test_support.hpp"

using vp_test::ScratchDir;

namespace {

constexpr const char* kScene = R"(fps: 10
frames: 11
rig:
  trajectory:
    type: waypoints
    points:
      - {position: [0, 0, 0.3], yaw_deg: 0, t: 0}
      - {position: [1, 0.5, 0.3], yaw_deg: 30, t: 1}
  cameras:
    - name: cam
      intrinsics: {fx: 4, fy: 4, cx: 1.5, cy: 1.5, width: 4, height: 4}
      pose: {position: [0.2, 0, 0.1], pitch_deg: 10}
objects:
  - name: ball
    type: sphere
    radius: 0.1
    trajectory: {type: circle, center: [3, 0, 0.5], radius: 1, period_s: 20}
)";

// The robot's pose at 0, 0.25, ... 1 s: TUM rows "t tx ty tz qx qy qz qw".
std::string poses() {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  for (int k = 0; k <= 4; ++k) {
    const double t = 0.25 * k, yaw = 30.0 * M_PI / 180.0 * t;
    char row[200];
    std::snprintf(row, sizeof row, "%.17g %.17g %.17g 0.3 0 0 %.17g %.17g\n", t, t, 0.5 * t, std::sin(yaw / 2),
                  std::cos(yaw / 2));
    out += row;
  }
  return out;
}

std::string pipeline(const std::string& transforms) {
  return std::string(R"(name: dynamic-chain
frames:
  - {child: cam, parent: cam_view, rpy_deg: [-90, 0, -90]}              # optical -> view (looks along x)
  - {child: cam_view, parent: body, translation: [0.2, 0, 0.1], rpy_deg: [0, 10, 0]}
  - {child: body, parent: world, dynamic: true}                          # poses.pose
nodes:
  - {id: scene, stage: sim.scene, params: {scene: scene.yaml}}
  - {id: poses, stage: io.pose_csv, params: {file: poses.txt, format: tum}}
  - id: to_world
    stage: geometry.transform
    params: {target_frame: world}
    inputs: {points: scene.positions.0)") +
         (transforms.empty() ? "" : ", transforms: " + transforms) + R"(}
  - id: evaluate
    stage: eval.position
    inputs: {estimate: to_world.points, truth: scene.positions_world}
)";
}

struct ChainRun {
  int exit_code = -1;
  std::string log;
  nlohmann::json metrics;
};

ChainRun run(const ScratchDir& dir, const std::string& transforms) {
  vp_test::write_text(dir / "scene.yaml", kScene);
  vp_test::write_text(dir / "poses.txt", poses());
  vp_test::write_text(dir / "p.yaml", pipeline(transforms));
  const std::string command = std::string(VISIONPIPE_CLI) + " run " + (dir / "p.yaml").string() + " --output " +
                              (dir / "out").string() + " --plugin-path " + VISIONPIPE_PLUGIN_DIR + " > " +
                              (dir / "log").string() + " 2>&1 < /dev/null";
  const int status = std::system(command.c_str());
  ChainRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.log = vp_test::read_text(dir / "log");
  if (r.exit_code == 0) r.metrics = nlohmann::json::parse(vp_test::read_text(dir / "out" / "metrics.json"));
  return r;
}

TEST(GeometryTransformPipeline, AnInterpolatedPoseStreamGivesTheWorldTruth) {
  ScratchDir dir;
  const ChainRun r = run(dir, "{from: [poses.pose], policy: interpolate, tolerance_ms: 300}");
  ASSERT_EQ(r.exit_code, 0) << r.log;
  const auto& m = r.metrics["evaluate"];
  EXPECT_EQ(m["matched_count"], 11);
  EXPECT_LT(m["max_error_mm"].get<double>(), 1e-6);
  EXPECT_EQ(r.metrics["to_world"]["max_transform_age_ms"], 0);
  EXPECT_EQ(r.metrics["to_world"]["transforms_matched_count"], 11);
}

// latest: frame 0.2 s uses the pose of 0 s (200 ms old), when the robot was 0.22 m away.
TEST(GeometryTransformPipeline, AHeldPoseIsReportedAndCostsAccuracy) {
  ScratchDir dir;
  const ChainRun r = run(dir, "[poses.pose]");
  ASSERT_EQ(r.exit_code, 0) << r.log;
  EXPECT_DOUBLE_EQ(r.metrics["to_world"]["max_transform_age_ms"].get<double>(), 200.0);
  EXPECT_GT(r.metrics["evaluate"]["max_error_mm"].get<double>(), 100.0);
}

// No pose stream connected: the declared dynamic edge has no sample, and the run says which.
TEST(GeometryTransformPipeline, AMissingDynamicEdgeFailsNamingIt) {
  ScratchDir dir;
  const ChainRun r = run(dir, "");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.log.find("node 'to_world' (stage geometry.transform, plugin geometry) failed in process at frame 0: the "
                       "dynamic transform 'body' -> 'world'"),
            std::string::npos)
      << r.log;
  EXPECT_NE(r.log.find("has no sample for this call"), std::string::npos) << r.log;
}

}  // namespace
