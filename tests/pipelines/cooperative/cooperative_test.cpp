// The pipelines of pipelines/cooperative run through the visionpipe CLI: train the paper's SVM with
// HOG and with HOG + Colour Names features, score both on held-back crops, and check that the
// Colour Names help (the RGB-D + IMU cooperative localisation paper: 73.08 % HOG alone, 89.26 %
// HOG + CN on its 200 test images). The figures are deterministic (seeded renderer, seeded split,
// deterministic SVM); the bounds sit a few points below the measured values (given with each), so
// a real regression fails while small changes of renderer or trainer do not.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../../core/cli/process.hpp"
#include "../../plugins/stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::cli_test::ProcessResult;
using visionpipe::cli_test::run_process;

const fs::path kPipelines = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "cooperative";

fs::path shared_data() {
  if (const char* env = std::getenv("VISIONPIPE_DATA"); env && *env) return env;
  return fs::path(VISIONPIPE_SOURCE_DIR) / ".." / "shared" / "data";
}

fs::path ball_set() { return shared_data() / "detect" / "robocup_msl_ball"; }

// The pipelines reach the shared data through ${data}.
ProcessResult run_pipeline(const std::string& name, const fs::path& output, std::vector<std::string> sets = {}) {
  std::vector<std::string> args = {"--var", "data=" + shared_data().string(), "run", (kPipelines / name).string(),
                                   "--output", output.string()};
  for (auto& s : sets) {
    args.push_back("--set");
    args.push_back(std::move(s));
  }
  return run_process(VISIONPIPE_CLI, args, std::chrono::seconds(120));
}

nlohmann::json metrics_of(const fs::path& output) {
  std::ifstream in(output / "metrics.json");
  return nlohmann::json::parse(in);
}

struct Scores {
  double hog = 0, hogcn = 0;
  nlohmann::json hog_metrics, hogcn_metrics;
};

// Trains with <prefix>train-<features>.yaml, then scores with <prefix>detector-<features>.yaml.
Scores train_and_score(const std::string& prefix, const std::string& model_suffix, const fs::path& dir,
                       const std::vector<std::string>& extra_sets = {}) {
  Scores s;
  for (const std::string features : {"hog", "hogcn"}) {
    const ProcessResult train = run_pipeline(prefix + "train-" + features + ".yaml", dir, extra_sets);
    EXPECT_EQ(train.exit_code, 0) << train.err;
    const fs::path model = dir / (features + "-" + model_suffix + ".json");
    EXPECT_TRUE(fs::is_regular_file(model)) << model;
    const fs::path out = dir / features;
    std::vector<std::string> sets = extra_sets;
    sets.push_back("detect.model=" + model.string());
    const ProcessResult detect = run_pipeline(prefix + "detector-" + features + ".yaml", out, sets);
    EXPECT_EQ(detect.exit_code, 0) << detect.err;
    const auto m = metrics_of(out);
    (features == "hog" ? s.hog : s.hogcn) = m.at("evaluate").at("recognition_rate_pct").get<double>();
    (features == "hog" ? s.hog_metrics : s.hogcn_metrics) = m;
  }
  return s;
}

// Synthetic robot crops: 600 training crops (seed 1), 200 test crops (seed 2).
// Measured: HOG 88.5 %, HOG + CN 92.5 % (of 200, 100 robots: 177 vs 185 correct). Bounds 80 % and
// 85 %: 17 and 15 more misclassified crops than measured.
TEST(Cooperative, SyntheticHogCnBeatsHog) {
  ScratchDir dir;
  const Scores s = train_and_score("", "synthetic", dir.path());
  EXPECT_DOUBLE_EQ(s.hog_metrics.at("evaluate").at("samples").get<double>(), 200);
  EXPECT_GE(s.hog, 80.0);
  EXPECT_GE(s.hogcn, 85.0);
  EXPECT_GT(s.hogcn, s.hog);
  // Both report precision, recall and AP alongside the rate.
  for (const auto* m : {&s.hog_metrics, &s.hogcn_metrics})
    for (const char* key : {"precision_pct", "recall_pct", "average_precision_pct", "true_negative_rate_pct"})
      EXPECT_TRUE(m->at("evaluate").contains(key)) << key;
}

// The sliding-window family on synthetic frames, cut down to run in seconds: 30 training frames
// without the mining round, 12 test frames (11 robots). Measured: AP 81.71 %, recall 100 %
// (11/11), precision 10.78 % (threshold -0.5 lets many weak windows through; the full pipelines'
// mining round removes most). Bounds: AP >= 70 %, recall >= 90 % (one robot of 11 may go).
TEST(Cooperative, SyntheticFramesGivePrecisionRecallAndAp) {
  ScratchDir dir;
  const ProcessResult train = run_pipeline("frames-train-hogcn.yaml", dir.path(),
                                           {"samples.count=30", "train.mining_rounds=0"});
  ASSERT_EQ(train.exit_code, 0) << train.err;
  const ProcessResult detect =
      run_pipeline("frames-detector-hogcn.yaml", dir / "detect",
                   {"samples.count=12", "detect.model=" + (dir / "hogcn-synthetic-frames.json").string()});
  ASSERT_EQ(detect.exit_code, 0) << detect.err;
  const auto evaluate = metrics_of(dir / "detect").at("evaluate");
  EXPECT_DOUBLE_EQ(evaluate.at("ground_truth_objects").get<double>(), 11);
  EXPECT_GE(evaluate.at("average_precision_pct").get<double>(), 70.0);
  EXPECT_GE(evaluate.at("recall_pct").get<double>(), 90.0);
  EXPECT_TRUE(evaluate.contains("precision_pct"));
}


// Real RoboCup ball crops, the crops of 25 % of the source frames held back (split_seed 1, grouped
// by pos.csv / neg.csv): 1306 training and 432 test crops (90 positive, 342 negative). Measured:
// HOG 96.06 %, HOG + CN 98.15 % (415 vs 424 of 432 correct). Bounds 92 % and 95 %: 17 and 13
// more misclassified crops than measured.
TEST(Cooperative, RealBallCropsHogCnBeatsHog) {
  const fs::path set = ball_set();
  if (!fs::is_directory(set / "pos")) GTEST_SKIP() << "no ball set at " << set << " (set VISIONPIPE_DATA)";
  ScratchDir dir;
  const Scores s = train_and_score("ball-", "ball", dir.path());
  const auto& evaluate = s.hog_metrics.at("evaluate");
  EXPECT_DOUBLE_EQ(evaluate.at("positives").get<double>(), 90);
  EXPECT_DOUBLE_EQ(evaluate.at("negatives").get<double>(), 342);
  EXPECT_GE(s.hog, 92.0);
  EXPECT_GE(s.hogcn, 95.0);
  EXPECT_GT(s.hogcn, s.hog);
}

TEST(Cooperative, EmptyTrainingFolderIsAClearErrorAndWritesNoModel) {
  ScratchDir dir;
  fs::create_directories(dir / "empty");
  fs::create_directories(dir / "neg");
  ASSERT_TRUE(cv::imwrite((dir / "neg" / "n.png").string(), cv::Mat(32, 32, CV_8UC3, cv::Scalar::all(9))));
  const ProcessResult r = run_pipeline("ball-train-hog.yaml", dir / "out",
                                       {"crops.positives=" + (dir / "empty").string(),
                                        "crops.negatives=" + (dir / "neg").string(), "crops.split_part=all", "crops.groups=[]"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("`positives`: folder '" + (dir / "empty").string() + "' holds no image"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "hog-ball.json"));
}

// Crops smaller than the smallest object the trainer accepts (min_positive_px, 8 px): refused,
// naming the size. (Crops between that and the 32 px window are scaled up to the window.)
TEST(Cooperative, CropsSmallerThanTheWindowMinimumAreAClearError) {
  ScratchDir dir;
  for (const char* sub : {"pos", "neg"}) {
    fs::create_directories(dir / sub);
    for (int i = 0; i < 3; ++i)
      ASSERT_TRUE(cv::imwrite((dir / sub / cv::format("c%d.png", i)).string(), cv::Mat(6, 6, CV_8UC3, cv::Scalar::all(i))));
  }
  const ProcessResult r = run_pipeline("ball-train-hog.yaml", dir / "out",
                                       {"crops.positives=" + (dir / "pos").string(),
                                        "crops.negatives=" + (dir / "neg").string(), "crops.split_part=all", "crops.groups=[]"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("smaller than min_positive_px"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("c0"), std::string::npos) << r.err;  // the frame's crop is named
  EXPECT_FALSE(fs::exists(dir / "out" / "hog-ball.json"));
}

}  // namespace
