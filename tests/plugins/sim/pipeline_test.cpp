// The shipped pipelines/sim/*.yaml through the visionpipe CLI, as a user runs them.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "../stage_test_support.hpp"

namespace {

namespace fs = std::filesystem;
using vp_test::ScratchDir;

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

CliRun cli(const std::string& args, const ScratchDir& dir) {
  const fs::path log = dir / "cli.log";
  const std::string command = std::string(VISIONPIPE_CLI) + " " + args + " --plugin-path " + VISIONPIPE_PLUGIN_DIR +
                              " > " + log.string() + " 2>&1 < /dev/null";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, vp_test::read_text(log)};
}

TEST(SimPipelines, AllValidate) {
  ScratchDir dir;
  for (const char* name : {"static_target", "panoramic_robot", "cooperative_robots", "service_robot"}) {
    const CliRun r = cli(std::string("validate ") + VISIONPIPE_SOURCE_DIR + "/pipelines/sim/" + name + "_dataset.yaml", dir);
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.output;
  }
}

TEST(SimPipelines, ServiceRobotDatasetRuns) {
  ScratchDir dir;
  const CliRun r = cli(std::string("run ") + VISIONPIPE_SOURCE_DIR + "/pipelines/sim/service_robot_dataset.yaml --frames 2 --output " +
                        dir.str(),
                    dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path data = dir / "service_robot";
  for (const char* file : {"dataset.json", "images/ceiling/000001.png", "images/head_left/000000.png",
                           "disparity/head_left_head_right/000001.pfm", "truth/000001.json"})
    EXPECT_TRUE(fs::exists(data / file)) << file;
  EXPECT_FALSE(fs::exists(data / "truth" / "000002.json")) << "--frames 2";
  const auto metrics = nlohmann::json::parse(vp_test::read_text(dir / "metrics.json"));
  EXPECT_EQ(metrics["scene"]["frames_count"], 2);
  EXPECT_EQ(metrics["save"]["frames_count"], 2);
  const auto dataset = nlohmann::json::parse(vp_test::read_text(data / "dataset.json"));
  EXPECT_EQ(dataset["cameras"].size(), 3u);
  EXPECT_EQ(dataset["cameras"][2]["mount"], "world");
}

TEST(SimPipelines, BadSceneFailsTheRunWithFileAndLine) {
  ScratchDir dir;
  vp_test::write_text(dir / "scene.yaml",
                      "rig:\n  cameras:\n    - {name: c, intrinsics: {fx: 10, fy: 10, cx: 3.5, cy: 3.5, width: 8, height: 8}}\n"
                      "objects:\n  - {name: ball, type: sphere, radius: -1}\n");
  vp_test::write_text(dir / "p.yaml",
                      "name: bad-scene\nnodes:\n  - id: scene\n    stage: sim.scene\n    params: {scene: scene.yaml}\n"
                      "  - id: save\n    stage: sim.dataset_writer\n    inputs: {truth: scene.truth}\n");
  const CliRun r = cli("run " + (dir / "p.yaml").string() + " --output " + (dir / "out").string(), dir);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find((dir / "scene.yaml").string() + ":5:40:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("radius must be positive, got -1"), std::string::npos) << r.output;
}

}  // namespace
