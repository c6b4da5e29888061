// The shipped pipelines of detect.dnn and detect.hsv through the visionpipe CLI:
//  - pipelines/panoramic/detector-yolo.yaml without its (unshipped) network stops at validation naming
//    the missing file, and runs end to end when pointed at the tiny Darknet network (tiny_networks.hpp);
//  - pipelines/detect/ball-hsv.yaml on the real RoboCup ball frames (skipped, visibly, without the
//    shared data): precision, recall and AP at IoU 0.5 on the 114 held-back frames. The run is
//    deterministic (fixed split, no randomness in detect.hsv); the bounds sit below the measured
//    values (given with each) by about a sixth, so a real regression fails while a small change of
//    the thresholds does not.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include <nlohmann/json.hpp>

#include "../../core/cli/process.hpp"
#include "../../plugins/stage_test_support.hpp"
#include "../../plugins/detect/dnn/tiny_networks.hpp"

namespace {

using namespace vp_test;
using visionpipe::cli_test::ProcessResult;
using visionpipe::cli_test::run_process;

const fs::path kPipelines = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines";

fs::path shared_data() {
  if (const char* env = std::getenv("VISIONPIPE_DATA"); env && *env) return env;
  return fs::path(VISIONPIPE_SOURCE_DIR) / ".." / "shared" / "data";
}

// The pipelines reach the shared data through ${data}.
ProcessResult run_pipeline(const std::string& name, const fs::path& output, const std::vector<std::string>& sets) {
  std::vector<std::string> args = {"--var", "data=" + shared_data().string(), "run", (kPipelines / name).string(),
                                   "--output", output.string()};
  for (const auto& s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  return run_process(VISIONPIPE_CLI, args, std::chrono::seconds(120));
}

nlohmann::json metrics_of(const fs::path& output) {
  std::ifstream in(output / "metrics.json");
  return nlohmann::json::parse(in);
}


}  // namespace

TEST(DetectorYoloPipeline, WithoutTheNetworkRunStopsAtValidationNamingTheFile) {
  ScratchDir dir;
  const ProcessResult r = run_pipeline("panoramic/detector-yolo.yaml", dir / "out", {});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("node 'detector'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("share/models/yolov3.cfg' does not exist"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[missing_file]"), std::string::npos) << r.err;
}

TEST(DetectorYoloPipeline, RunsEndToEndOnTheTinyNetwork) {
  ScratchDir dir;
  write_tiny_darknet(dir);
  const ProcessResult r = run_pipeline(
      "panoramic/detector-yolo.yaml", dir / "out",
      {"detector.model=" + (dir / "tiny.cfg").string(), "detector.weights=" + (dir / "tiny.weights").string(),
       "detector.names=" + (dir / "tiny.names").string(), "detector.input_width=64", "detector.input_height=64",
       "scene.frames=2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = metrics_of(dir / "out");
  EXPECT_EQ(m.at("detector").at("frames_count").get<double>(), 2);
  EXPECT_EQ(m.at("evaluate").at("samples").get<double>(), 2);
  // Frames 0 and 1 show the robot to camera 0 (the first 20 frames are in front of pair 0).
  EXPECT_EQ(m.at("evaluate").at("ground_truth_objects").get<double>(), 2);
}

TEST(BallHsvPipeline, PrecisionRecallAndApOnTheHeldBackRealFrames) {
  const fs::path set = shared_data() / "detect" / "robocup_msl_ball";
  if (!fs::is_directory(set / "images")) GTEST_SKIP() << "no ball set at " << set << " (set VISIONPIPE_DATA)";
  ScratchDir dir;
  const ProcessResult r = run_pipeline("detect/ball-hsv.yaml", dir / "out", {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto e = metrics_of(dir / "out").at("evaluate");
  EXPECT_EQ(e.at("samples").get<double>(), 114);
  EXPECT_EQ(e.at("ground_truth_objects").get<double>(), 109);
  EXPECT_GE(e.at("recall_pct").get<double>(), 32.0);                // measured 38.5
  EXPECT_GE(e.at("precision_pct").get<double>(), 5.5);              // measured 6.6
  EXPECT_GE(e.at("average_precision_pct").get<double>(), 13.0);     // measured 16.0
}
