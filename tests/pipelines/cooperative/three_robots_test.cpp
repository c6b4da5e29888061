// The three-robot chain of pipelines/cooperative through the visionpipe CLI: robot 1 locates
// robot 2, robot 2 (placed by that, turned by its IMU) locates robots 1 and 3, each within the
// issue's 2 cm, the error growing along the chain; robot 2 rocking costs little with its full
// attitude and tens of millimetres under the planar assumption; the same chain as three processes
// over DDS gives the same figures, bit for bit. Deterministic (seeded renderer, sensor and IMU
// noise), so the bounds sit a little above the measured figures given with each.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "../../core/cli/process.hpp"
#include "../../plugins/stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::cli_test::ProcessResult;
using visionpipe::cli_test::run_process;

const fs::path kPipelines = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "cooperative";

ProcessResult run_pipeline(const std::string& name, const fs::path& output) {
  return run_process(VISIONPIPE_CLI, {"run", (kPipelines / name).string(), "--output", output.string()},
                     std::chrono::seconds(300));
}

nlohmann::json metrics_of(const fs::path& output) {
  std::ifstream in(output / "metrics.json");
  return nlohmann::json::parse(in);
}

double number(const nlohmann::json& m, const char* node, const char* key) { return m.at(node).at(key).get<double>(); }

// Topics of this test process only, so parallel runs of the suite never meet.
std::string topic(const std::string& name) { return "vp_test/" + std::to_string(::getpid()) + "/" + name; }

}  // namespace

// Measured (mean / max mm, frames scored): robot 2 by robot 1 3.55 / 5.43 (60; the depth's bias
// and robot 1's yaw drifting on its gyro bias, 0.001 rad/s x 6 s x 0.8 m = 4.8 mm by the end);
// robot 1 by robot 2 2.75 / 3.38 (23, before robot 2 turns away); robot 3 by robot 2 6.47 / 7.70
// (22, after the turn: robot 2's position error plus its yaw drift over the turn plus robot 3's own
// measurement). Goal 20 mm; bounds 5 / 7, 4 / 5, 9 / 11 mm; robot 3 worse than robot 2 (the chain).
TEST(CooperativeThreeRobots, EveryRobotWithinTwoCentimetresAndTheChainAddsError) {
  ScratchDir dir;
  const ProcessResult r = run_pipeline("three-robots.yaml", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = metrics_of(dir.path());
  EXPECT_EQ(number(m, "robot2", "matched_count"), 60);
  EXPECT_GE(number(m, "robot1", "matched_count"), 20);
  EXPECT_GE(number(m, "robot3", "matched_count"), 20);
  EXPECT_LT(number(m, "robot2", "mean_error_mm"), 5.0);
  EXPECT_LT(number(m, "robot2", "max_error_mm"), 7.0);
  EXPECT_LT(number(m, "robot1", "mean_error_mm"), 4.0);
  EXPECT_LT(number(m, "robot1", "max_error_mm"), 5.0);
  EXPECT_LT(number(m, "robot3", "mean_error_mm"), 9.0);
  EXPECT_LT(number(m, "robot3", "max_error_mm"), 11.0);
  EXPECT_GT(number(m, "robot3", "mean_error_mm"), number(m, "robot2", "mean_error_mm"));
  EXPECT_EQ(number(m, "link2", "no_observer_count"), 0);
  // The composed covariance against the errors: mean NEES measured 0.18 / 1.92 / 0.84 (robots
  // 1 / 2 / 3), every frame within the 95 % bound: consistent, on the cautious side (the 0.5 deg
  // attitude sigma is above the filters' drift here). Bounds: mean NEES at most 4 (3 = exact),
  // 90 % of the frames within the bound.
  for (const char* robot : {"robot1", "robot2", "robot3"}) {
    EXPECT_EQ(number(m, robot, "nees_count"), number(m, robot, "matched_count")) << robot;
    EXPECT_LT(number(m, robot, "mean_nees"), 4.0) << robot;
    EXPECT_GE(number(m, robot, "nees_within_95_pct"), 90.0) << robot;
  }
  EXPECT_GT(number(m, "locate2", "truncated_count"), 0) << "robots leaving and entering robot 2's view are cut boxes";
}

// Robot 2 rolling 7.8 deg and pitching 5.1 deg (3 s period). Measured: full attitude, robot 1
// 2.81 / 3.54 and robot 3 5.93 / 6.96 mm; planar (roll = pitch = 0), 40.8 / 68.6 and 49.7 / 72.0
// mm, almost all vertical (the tilt over the 0.8-1 m lever). Bounds: full within 9 / 11 mm; planar
// over 25 mm mean and 4x the full run's for both robots robot 2 localizes; robot 2 itself
// (measured by level robot 1) the same in both.
TEST(CooperativeThreeRobots, TiltShowsWhatThePlanarAssumptionCosts) {
  ScratchDir dir;
  ASSERT_EQ(run_pipeline("three-robots-tilted.yaml", dir / "full").exit_code, 0);
  const ProcessResult planar_run = run_pipeline("three-robots-tilted-planar.yaml", dir / "planar");
  ASSERT_EQ(planar_run.exit_code, 0) << planar_run.err;
  const auto full = metrics_of(dir / "full");
  const auto planar = metrics_of(dir / "planar");
  for (const char* robot : {"robot1", "robot3"}) {
    SCOPED_TRACE(robot);
    EXPECT_LT(number(full, robot, "mean_error_mm"), 9.0);
    EXPECT_LT(number(full, robot, "max_error_mm"), 11.0);
    EXPECT_GT(number(planar, robot, "mean_error_mm"), 25.0);
    EXPECT_GT(number(planar, robot, "mean_error_mm"), 4 * number(full, robot, "mean_error_mm"));
    EXPECT_GT(number(planar, robot, "mean_abs_error_z_mm"), 0.8 * number(planar, robot, "mean_error_mm"));
    // The covariance knows nothing of the tilt the planar attitude drops: mean NEES 21.7 / 29.9
    // (bound: over 10), against 0.27 / 0.71 with the full attitude (bound: under 4).
    EXPECT_GT(number(planar, robot, "mean_nees"), 10.0);
    EXPECT_LT(number(full, robot, "mean_nees"), 4.0);
  }
  EXPECT_DOUBLE_EQ(number(planar, "robot2", "mean_error_mm"), number(full, "robot2", "mean_error_mm"));
}

// three-robots-processes.yaml: one process per robot, positions over DDS on loopback. Every
// evaluation equals the single process's, every metric exactly; nothing lost.
TEST(CooperativeThreeRobots, ThreeProcessesGiveTheSameFiguresAsOne) {
  ScratchDir dir;
  ASSERT_EQ(run_pipeline("three-robots.yaml", dir / "one").exit_code, 0);
  const fs::path group = dir / "group.yaml";
  {
    std::ofstream out(group);
    out << "group: test\nenvironment: {CYCLONEDDS_URI: \"file://"
        << (fs::path(VISIONPIPE_SOURCE_DIR) / "share/transport/loopback.xml").string() << "\"}\npipelines:\n";
    const std::string one = topic("robot1"), two = topic("robot2");
    out << "  - {name: robot3, pipeline: " << (kPipelines / "three-robots-robot3.yaml").string()
        << ", set: {from_robot2.topic: " << two << "}}\n";
    out << "  - {name: robot2, pipeline: " << (kPipelines / "three-robots-robot2.yaml").string()
        << ", set: {from_robot1.topic: " << one << ", send.topic: " << two << "}}\n";
    out << "  - {name: robot1, pipeline: " << (kPipelines / "three-robots-robot1.yaml").string()
        << ", set: {send.topic: " << one << "}}\n";
  }
  const ProcessResult r =
      run_process(VISIONPIPE_CLI, {"launch", group.string(), "--output", (dir / "three").string()}, std::chrono::seconds(420));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("3 pipelines, exit status 0"), std::string::npos) << r.out;
  const auto single = metrics_of(dir / "one");
  const std::vector<std::pair<std::string, std::string>> scored = {
      {"robot1", "robot2"}, {"robot2", "robot1"}, {"robot2", "robot3"}, {"robot3", "robot3"}};
  for (const auto& [process, node] : scored) {
    SCOPED_TRACE(process + "/" + node);
    const auto split = metrics_of(dir / "three" / process).at(node);
    EXPECT_EQ(split, single.at(node)) << "every metric of the evaluation, exactly";
    EXPECT_GT(split.at("matched_count").get<double>(), 0);
  }
  for (const auto& [process, node] : {std::pair{"robot2", "from_robot1"}, {"robot3", "from_robot2"}}) {
    const auto m = metrics_of(dir / "three" / process).at(node);
    EXPECT_EQ(m.at("received_count").get<double>(), 60) << node;
    EXPECT_EQ(m.at("lost_count").get<double>(), 0) << node;
  }
  const std::string csv = read_text(dir / "three" / "robot3" / "robot3_positions.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + number(single, "link2", "points_count")) << "header + every point";
}
