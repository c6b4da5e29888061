// The shipped pipelines of detect.dnn and detect.hsv through the visionpipe CLI:
//  - pipelines/panoramic/detector-yolo.yaml without its (unshipped) network stops at validation naming
//    the missing file, and runs end to end when pointed at the tiny Darknet network (tiny_networks.hpp);
//  - pipelines/panoramic/detector-net.yaml: the shipped network (share/models/panoramic-robot-net.onnx,
//    trained by share/training/train_detector.py) on held-back rendered frames, land and underwater,
//    of the robot, the amphibious run's target and the formation's robot 0;
//    AP at IoU 0.5 bounds below the measured values (see the test);
//  - pipelines/detect/ball-hsv.yaml on the real RoboCup ball frames (skipped, visibly, without the
//    shared data): precision, recall and AP at IoU 0.5 on the 114 held-back frames. The run is
//    deterministic (fixed split, no randomness in detect.hsv); the bounds sit below the measured
//    values (given with each) by about a sixth, so a real regression fails while a small change of
//    the thresholds does not;
//  - pipelines/detect/ball-net.yaml: the network trained on the real ball frames, on the same 114
//    held-back frames (skipped in the same way).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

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
ProcessResult run_pipeline(const std::string& name, const fs::path& output, const std::vector<std::string>& sets,
                           const std::vector<std::string>& vars = {}) {
  std::vector<std::string> args = {"--var", "data=" + shared_data().string()};
  for (const auto& v : vars) {
    args.push_back("--var");
    args.push_back(v);
  }
  for (const std::string& a : {std::string("run"), (kPipelines / name).string(), std::string("--output"), output.string()})
    args.push_back(a);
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

// The shipped network on held-back frames it never saw in training: camera 0 of the panoramic
// scene (robot positions drawn with seeds 1-4; training used 11-14 and 21-24), frames 0-39: the
// robot 1.25-1.75 m in front of pair 0 in frames 0-19, then in front of pair 1 (out of camera 0's
// view: any box there is a false positive); and the amphibious run's and the formation's targets
// (their own runs' camera 0; training used seeds 31-34, 41-44, 51-54). Everything is deterministic (seeded renderer, fixed
// weights, OpenCV DNN on the CPU), so the figures repeat; the bounds sit below the measured ones
// (given with them) by a margin that absorbs another CPU's float summation order but not a
// network that stopped finding the robot, or a decoding that put its boxes off by a cell.
TEST(DetectorNetPipeline, ShippedNetworkFindsTheRobotOnHeldBackLandAndUnderwaterFrames) {
  struct Look {
    const char* scene;
    int first_frame, truth_objects;  // 40 frames from first_frame, with this many robot boxes
    double min_ap, min_recall, min_precision, min_mean_iou;
  };
  const Look looks[] = {
      // The robot (frames 0-39: in front of pair 0 in 0-19). Measured with the first network on both
      // looks: AP, recall and precision 100 % (no false positive at score 0.05), mean IoU 0.830
      // land / 0.844 under water; the retrained one's 160-frame figures are in detector-net.yaml
      // (AP 100 %, IoU 0.853 / 0.859). Every look's bounds allow four of 40 frames' targets (two
      // of the robot's 20) missed or ranked below a false positive (AP, recall 90 %), false
      // positives down to precision 85 %, and boxes a little looser (IoU 0.75); a decoding off by
      // a cell (16 input px = 31 image px on a 40 px target) drops the IoU under 0.3 and the AP to 0.
      {"panoramic_robot_cam0.yaml", 0, 20, 90.0, 90.0, 85.0, 0.75},
      {"panoramic_robot_underwater_cam0.yaml", 0, 20, 90.0, 90.0, 85.0, 0.75},
      // The amphibious run's target 0 (camera 0 of panoramic_amphibious.yaml, frames 30-69: in the
      // air to frame 35, diving, under water from 36; the target in every frame). Measured: AP,
      // recall and precision 97.5 % (one target missed, one false box), mean IoU 0.798.
      {"panoramic_amphibious_cam0.yaml", 30, 40, 90.0, 90.0, 85.0, 0.75},
      // The formation's robot 0 (camera 0 of panoramic_formation_cam0.yaml, all 40 frames).
      // Measured: AP and recall 100 %, precision 90.9 % (4 false boxes at score 0.05), mean IoU 0.868.
      {"panoramic_formation_cam0.yaml", 0, 40, 90.0, 90.0, 85.0, 0.75},
  };
  for (const Look& look : looks) {
    SCOPED_TRACE(look.scene);
    ScratchDir dir;
    const fs::path scene = fs::path(VISIONPIPE_SOURCE_DIR) / "share" / "scenes" / look.scene;
    const ProcessResult r =
        run_pipeline("panoramic/detector-net.yaml", dir / "out",
                     {"scene.first_frame=" + std::to_string(look.first_frame), "scene.frames=40"}, {"scene=" + scene.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto m = metrics_of(dir / "out");
    const auto e = m.at("evaluate");
    EXPECT_EQ(e.at("samples").get<double>(), 40);
    EXPECT_EQ(e.at("ground_truth_objects").get<double>(), look.truth_objects);
    EXPECT_GE(e.at("average_precision_pct").get<double>(), look.min_ap);
    EXPECT_GE(e.at("recall_pct").get<double>(), look.min_recall);
    EXPECT_GE(e.at("precision_pct").get<double>(), look.min_precision);
    EXPECT_GE(e.at("mean_iou").get<double>(), look.min_mean_iou);
    EXPECT_EQ(m.at("detector").at("frames_count").get<double>(), 40);
    std::cout << "[ figures  ] " << look.scene << ": AP " << e.at("average_precision_pct").get<double>() << " %, recall "
              << e.at("recall_pct").get<double>() << " %, precision " << e.at("precision_pct").get<double>()
              << " %, mean IoU " << e.at("mean_iou").get<double>() << "\n";
  }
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

// pipelines/detect/ball-net.yaml: the network train_detector.py trained on the 341 real training
// frames (share/models/robocup-ball-net.onnx), on the 114 held-back real frames (109 balls) the
// HOG + CN and HSV ball detectors are scored on (AP 59.97 % and 16.0 % there). Deterministic
// (fixed split, fixed weights, OpenCV DNN on the CPU, score 0.05, up to 10 boxes a frame); the
// bounds sit below the measured values (given with each) by a margin for another CPU's float
// summation order and a few balls ranked differently (AP 78 %: about 8 of the 109 balls lost), and
// still above HOG + CN's AP, so a network that fell back to HOG + CN's level, or a decoding off by
// a cell (16 px on a 22 px ball: IoU under 0.5, AP ~0), fails.
TEST(BallNetPipeline, PrecisionRecallAndApOnTheHeldBackRealFrames) {
  const fs::path set = shared_data() / "detect" / "robocup_msl_ball";
  if (!fs::is_directory(set / "images")) GTEST_SKIP() << "no ball set at " << set << " (set VISIONPIPE_DATA)";
  ScratchDir dir;
  const ProcessResult r = run_pipeline("detect/ball-net.yaml", dir / "out", {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = metrics_of(dir / "out");
  const auto e = m.at("evaluate");
  EXPECT_EQ(e.at("samples").get<double>(), 114);
  EXPECT_EQ(e.at("ground_truth_objects").get<double>(), 109);
  EXPECT_GE(e.at("average_precision_pct").get<double>(), 78.0);  // measured 85.54
  EXPECT_GE(e.at("recall_pct").get<double>(), 85.0);             // measured 90.83 (99 of 109)
  EXPECT_GE(e.at("precision_pct").get<double>(), 38.0);          // measured 45.83 (99 of 216)
  EXPECT_GE(e.at("mean_iou").get<double>(), 0.65);               // measured 0.730
  EXPECT_EQ(m.at("detector").at("frames_count").get<double>(), 114);
}
