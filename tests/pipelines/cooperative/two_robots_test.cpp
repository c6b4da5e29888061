// The two-robot localisation of pipelines/cooperative through the visionpipe CLI: the underwater
// depth-correction fit (depth-correction-fit.yaml) recovers the paper's a and b from the synthetic
// sensor; its model file then corrects the depth of two-robots.yaml, which locates robot 2 from
// robot 1's RGB-D camera within the issue's 2 cm. Deterministic (seeded renderer and sensor), so
// the bounds sit just above the measured figures given with each.
#include <gtest/gtest.h>

#include <cstdlib>
#include <algorithm>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../../core/cli/process.hpp"
#include "../../plugins/stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::cli_test::ProcessResult;
using visionpipe::cli_test::run_process;

const fs::path kPipelines = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "cooperative";

ProcessResult run_pipeline(const std::string& name, const fs::path& output, std::vector<std::string> sets = {}) {
  std::vector<std::string> args = {"run", (kPipelines / name).string(), "--output", output.string()};
  for (auto& s : sets) {
    args.push_back("--set");
    args.push_back(std::move(s));
  }
  return run_process(VISIONPIPE_CLI, args, std::chrono::seconds(300));
}

nlohmann::json metrics_of(const fs::path& output) {
  std::ifstream in(output / "metrics.json");
  return nlohmann::json::parse(in);
}

double number(const nlohmann::json& node, const char* key) { return node.at(key).get<double>(); }

// The fit over 30 frames of depth1 (stride 4: 571 383 pairs, measured 0.27-3.58 m) against the
// sensor's a = 0.778, b = 72.89 mm. Measured: a = 0.777974, b = 72.956 mm, residual rms 5.61 mm
// (the sensor's noise: 1.2 mm at 1 m growing as z^2, times a), max 36.6 mm (a far wall pixel).
// Bounds: a within 0.001, b within 1 mm, rms under 7 mm, max under 50 mm.
TEST(CooperativeTwoRobots, DepthFitRecoversTheUnderwaterCorrection) {
  ScratchDir dir;
  const ProcessResult r = run_pipeline("depth-correction-fit.yaml", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto fit = metrics_of(dir.path()).at("fit");
  EXPECT_NEAR(number(fit, "a"), 0.778, 0.001);
  EXPECT_NEAR(number(fit, "b_mm"), 72.89, 1.0);
  EXPECT_LT(number(fit, "rms_residual_mm"), 7.0);
  EXPECT_LT(number(fit, "max_residual_mm"), 50.0);
  EXPECT_GT(number(fit, "pairs_count"), 500000);
  EXPECT_NE(read_text(dir / "underwater-linear.yaml").find("depth_linear_model:"), std::string::npos);
}

// Robot 2 at 30 positions 0.65-1.15 m ahead of robot 1, located through the registered depth
// camera with the model the fit pipeline just wrote. Measured (errors in robot 1's body frame):
// mean 1.46 mm, max 2.26 mm; per axis mean |e| / max |e|: x (depth) 1.00 / 1.50, y (lateral)
// 0.71 / 1.45, z (vertical) 0.71 / 1.17 mm. The issue's goal is 20 mm; the bounds sit at 2.5 mm
// mean and 4 mm max, 2.5 mm per axis. Without the correction (a = 1, b = 0) the same run is off by
// 61.8 mm on average (132 mm at most; two-robots-uncorrected.yaml): bound, more than 40 mm. The
// mean in place of the median (two-robots-mean.yaml): 1.65 mm (no outliers in the window here;
// the stage test shows the difference with them). The central 20 % of the box matters: the whole
// box (window_fraction 1) gives 37.0 mm, the sphere's curvature putting the median depth behind
// the nearest point.
TEST(CooperativeTwoRobots, RobotTwoWithinTwoCentimetres) {
  ScratchDir dir;
  ASSERT_EQ(run_pipeline("depth-correction-fit.yaml", dir / "fit").exit_code, 0);
  const std::string model = "correct.model=" + (dir / "fit" / "underwater-linear.yaml").string();
  const ProcessResult r = run_pipeline("two-robots.yaml", dir / "median", {model});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = metrics_of(dir / "median");
  const auto& e = m.at("evaluate");
  EXPECT_EQ(number(e, "matched_count"), 30);
  EXPECT_EQ(number(e, "missed_count"), 0);
  // The covariance (depth.at_detections: 1 mm floor along the ray, half a pixel across) against
  // the errors: mean NEES measured 3.44 (3 when exact). Bounds: 1.5-6.
  EXPECT_GT(number(e, "mean_nees"), 1.5);
  EXPECT_LT(number(e, "mean_nees"), 6.0);
  EXPECT_EQ(number(m.at("locate"), "no_depth_count"), 0);
  EXPECT_LT(number(e, "mean_error_mm"), 2.5);
  EXPECT_LT(number(e, "max_error_mm"), 4.0);
  for (const char* axis : {"x", "y", "z"}) {
    EXPECT_LT(number(e, ("mean_abs_error_" + std::string(axis) + "_mm").c_str()), 2.5) << axis;
    EXPECT_LT(number(e, ("max_abs_error_" + std::string(axis) + "_mm").c_str()), 4.0) << axis;
  }

  const ProcessResult mean = run_pipeline("two-robots-mean.yaml", dir / "mean", {model});
  ASSERT_EQ(mean.exit_code, 0) << mean.err;
  EXPECT_LT(number(metrics_of(dir / "mean").at("evaluate"), "mean_error_mm"), 3.0);

  const ProcessResult raw = run_pipeline("two-robots-uncorrected.yaml", dir / "uncorrected");
  ASSERT_EQ(raw.exit_code, 0) << raw.err;
  EXPECT_GT(number(metrics_of(dir / "uncorrected").at("evaluate"), "mean_error_mm"), 40.0);
}


// The same localization from a TUM RGB-D recording: two-robots-tum-export.yaml writes the
// scene's colour and registered, biased depth in the TUM layout; two-robots-tum.yaml reads it with
// io.tum_rgbd. Measured: 30 of 30 frames, mean 1.48 mm, max 2.16 mm (in memory: 1.46 / 2.26 mm;
// the 16-bit depth's 0.2 mm steps and the registration before writing make the difference).
// Bounds: all 30 matched, mean within 0.2 mm of the in-memory run's measured 1.46 mm, max 3 mm.
TEST(CooperativeTwoRobots, ATumRecordingOfTheSceneGivesTheSameLocalization) {
  ScratchDir dir;
  const ProcessResult exported = run_pipeline("two-robots-tum-export.yaml", dir / "export");
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_EQ(number(metrics_of(dir / "export").at("record"), "frames_written_count"), 30);
  std::vector<std::string> args = {"run", (kPipelines / "two-robots-tum.yaml").string(), "--output", (dir / "read").string(),
                                   "--var", "recording=" + (dir / "export" / "recording").string()};
  const ProcessResult r = run_process(VISIONPIPE_CLI, args, std::chrono::seconds(300));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto e = metrics_of(dir / "read").at("evaluate");
  EXPECT_EQ(number(e, "matched_count"), 30);
  EXPECT_NEAR(number(e, "mean_error_mm"), 1.46, 0.2);
  EXPECT_LT(number(e, "max_error_mm"), 3.0);
  EXPECT_EQ(number(metrics_of(dir / "read").at("tum"), "frames_count"), 30);
}

// Registration: locate's aligned depth (depth1's corrected reading warped into rgb1 through the
// frame tree's R, T) against the renderer's exact depth of rgb1, on the first 5 frames (a
// pipeline extending two-robots.yaml with two image writers, 32-bit TIFF). Where both have a
// depth, the differences are the sensor's noise and the fit's residual, except at occlusion
// edges (the two cameras see round robot 2 differently). Measured: 80.6 % of rgb1's pixels have
// both, |aligned - exact| median 0.54 mm, 99th percentile 16.5 mm, 0.12 % beyond 5 cm. With
// depth1's 0.5 deg yaw and 0.3 deg pitch left out of the frame tree (R = I): median 6.1 mm, 99th
// percentile 81 mm, 3.3 % beyond 5 cm, so the bounds (1 mm, 25 mm, 0.5 %) catch an R not applied.
TEST(CooperativeTwoRobots, AlignedDepthMatchesTheColourCamerasExactDepth) {
  ScratchDir dir;
  write_text(dir / "registration.yaml", "extends: " + (kPipelines / "two-robots.yaml").string() + R"(
name: two-robots-registration
nodes:
  - id: save_aligned
    stage: io.image_writer
    params: {directory: aligned, filename: "{index:03}.tif"}
    inputs: {image: locate.aligned_depth}
  - id: save_exact
    stage: io.image_writer
    params: {directory: exact, filename: "{index:03}.tif"}
    inputs: {image: scene.depth.0}
)");
  const ProcessResult r = run_process(VISIONPIPE_CLI, {"run", (dir / "registration.yaml").string(), "--output",
                                                       (dir / "out").string(), "--frames", "5"},
                                      std::chrono::seconds(300));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<float> differences;
  double both = 0, pixels = 0;
  for (int k = 0; k < 5; ++k) {
    char name[16];
    std::snprintf(name, sizeof name, "%03d.tif", k);
    const cv::Mat aligned = cv::imread((dir / "out" / "aligned" / name).string(), cv::IMREAD_UNCHANGED);
    const cv::Mat exact = cv::imread((dir / "out" / "exact" / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(aligned.type(), CV_32FC1);
    ASSERT_EQ(exact.type(), CV_32FC1);
    for (int y = 0; y < exact.rows; ++y)
      for (int x = 0; x < exact.cols; ++x) {
        const float a = aligned.at<float>(y, x), e = exact.at<float>(y, x);
        pixels += 1;
        if (a > 0 && e > 0) {
          both += 1;
          differences.push_back(std::abs(a - e));
        }
      }
  }
  std::sort(differences.begin(), differences.end());
  const double median_mm = 1000 * differences[differences.size() / 2];
  const double p99_mm = 1000 * differences[differences.size() * 99 / 100];
  const double beyond_5cm_pct =
      100.0 * static_cast<double>(differences.end() - std::upper_bound(differences.begin(), differences.end(), 0.05f)) /
      static_cast<double>(differences.size());
  EXPECT_GT(100 * both / pixels, 75.0);
  EXPECT_LT(median_mm, 1.0);
  EXPECT_LT(p99_mm, 25.0);
  EXPECT_LT(beyond_5cm_pct, 0.5);
}

// two-robots-{hog,hogcn}.yaml: robot 2's box from the paper's detector (the shipped models of
// share/models, trained on the scene's training variant, which never renders a test position) in
// place of the renderer's. Measured on the 30 frames (HOG / HOG + CN): 30 / 30 robots found at IoU
// 0.5, no false positive; IoU with the renderer's box mean 0.877 / 0.881, min 0.776 / 0.792; 3-D
// error mean 12.85 / 12.37 mm, max 26.48 / 26.48 mm; depth axis (body x) mean |e| 1.33 / 1.27 mm,
// lateral (y) 6.30 / 6.15, vertical (z) 9.35 / 8.85 mm. The window grid (one 8 px cell of the
// 64 px window, about 1/8 of the box side, at size steps of 5 %) puts the box's centre off by up
// to a few % of its side: lateral and vertical errors; the depth, the median of the box's central
// 20 %, still lies on the sphere. Bounds, with room for a window that shifts on another compiler:
// at least 29 robots found and located, mean IoU over 0.83, min over 0.7, mean error under 16 mm
// (the issue's 20 mm goal holds), max under 35 mm, depth axis mean under 2.5 mm. A detector that
// misses robot 2, or boxes that are not robot 2 (label not 1), fails the counts.
void expect_detector_localisation(const fs::path& output, const std::string& what) {
  const auto m = metrics_of(output);
  const auto& boxes = m.at("evaluate_boxes");
  const auto& e = m.at("evaluate");
  EXPECT_GE(number(boxes, "true_positives"), 29) << what;
  EXPECT_LE(number(boxes, "false_positives"), 1) << what;
  EXPECT_GT(number(boxes, "mean_iou"), 0.83) << what;
  EXPECT_GT(number(boxes, "min_iou"), 0.7) << what;
  EXPECT_GE(number(e, "matched_count"), 29) << what;
  EXPECT_EQ(number(e, "extra_count"), 0) << what;
  EXPECT_LT(number(e, "mean_error_mm"), 16.0) << what;
  EXPECT_LT(number(e, "max_error_mm"), 35.0) << what;
  EXPECT_LT(number(e, "mean_abs_error_x_mm"), 2.5) << what;
}

TEST(CooperativeTwoRobots, DetectorBoxesLocateRobotTwo) {
  ScratchDir dir;
  for (const char* features : {"hog", "hogcn"}) {
    const std::string name = std::string("two-robots-") + features + ".yaml";
    const ProcessResult r = run_pipeline(name, dir / features);
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    expect_detector_localisation(dir / features, name);
  }
}

// The shipped HOG + CN model's record (share/models/README.md) holds: train-two-robots-hogcn.yaml
// trains on 60 frames, 120 positives (each box and its mirror image), in well under the 2 minutes
// allowed (measured 25 s), and the model it writes locates robot 2 within the same bounds.
TEST(CooperativeTwoRobots, TrainingPipelineReproducesTheShippedDetector) {
  ScratchDir dir;
  const ProcessResult train = run_pipeline("train-two-robots-hogcn.yaml", dir / "train");
  ASSERT_EQ(train.exit_code, 0) << train.err;
  const auto t = metrics_of(dir / "train").at("train");
  EXPECT_EQ(number(t, "frames_count"), 60);
  EXPECT_EQ(number(t, "positives_count"), 120);
  EXPECT_GT(number(t, "training_accuracy_pct"), 99.0);
  const fs::path model = dir / "train" / "hogcn-two-robots.json";
  ASSERT_TRUE(fs::exists(model));
  const std::vector<std::string> args = {"run", (kPipelines / "two-robots-hogcn.yaml").string(), "--output",
                                         (dir / "run").string(), "--var", "detector_model=" + model.string()};
  const ProcessResult r = run_process(VISIONPIPE_CLI, args, std::chrono::seconds(300));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_detector_localisation(dir / "run", "two-robots-hogcn.yaml with the model just trained");
}

}  // namespace
