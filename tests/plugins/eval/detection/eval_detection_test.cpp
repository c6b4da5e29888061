// eval.detection on small cases whose scores are worked out by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>

#include "../../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Detection;
using visionpipe::Detections;
using visionpipe::Metrics;

Detections boxes(std::vector<Detection> items, cv::Size size = {}) {
  Detections d;
  d.items = std::move(items);
  d.image_size = size;
  return d;
}

Detection box(double x, double y, double w, double h, double score = 1.0, int label = 0) {
  return {cv::Rect2d(x, y, w, h), score, label, ""};
}

struct Scores {
  std::vector<std::shared_ptr<const Metrics>> per_frame;
  std::map<std::string, double> m;
};

// Runs eval.detection on (detections, truth) pairs, one per frame.
Scores evaluate(const std::string& params, const std::vector<std::pair<Detections, Detections>>& frames) {
  ScratchDir dir;
  auto h = make_stage("stage: eval.detection\nparams: " + params + "\n", dir.path());
  for (const auto& [detections, truth] : frames) {
    h.push("detections", detections);
    h.push("truth", truth);
    h.run_frame();
  }
  h.close();
  return {h.outputs_as<Metrics>("metrics"), h.metrics().values};
}

const Detections kNone = boxes({});
Detections crop_positive() { return boxes({box(0, 0, 32, 32)}); }
Detections detected(double score) { return boxes({box(0, 0, 32, 32, score)}); }

// 4 positive and 6 negative crops. Detected: 3 positives (scores 0.9, 0.6, 0.4) and 1 negative
// (0.7). TP 3, FN 1, TN 5, FP 1: recognition (3 + 5) / 10 = 80 %, precision 3/4, recall 3/4,
// true-negative rate 5/6.
// AP: ranked 0.9 T, 0.7 F, 0.6 T, 0.4 T against 4 positives: precisions at the hits 1, 2/3, 3/4;
// made non-increasing from the right: 1, 3/4, 3/4; AP = (1 + 3/4 + 3/4) / 4 = 62.5 %.
TEST(EvalDetection, CropsRecognitionRateAndRankedPrecision) {
  const Scores r = evaluate("{mode: crops}", {{detected(0.9), crop_positive()},
                                           {detected(0.6), crop_positive()},
                                           {detected(0.4), crop_positive()},
                                           {kNone, crop_positive()},
                                           {detected(0.7), kNone},
                                           {kNone, kNone},
                                           {kNone, kNone},
                                           {kNone, kNone},
                                           {kNone, kNone},
                                           {kNone, kNone}});
  EXPECT_DOUBLE_EQ(r.m.at("recognition_rate_pct"), 80.0);
  EXPECT_DOUBLE_EQ(r.m.at("true_positives"), 3);
  EXPECT_DOUBLE_EQ(r.m.at("false_negatives"), 1);
  EXPECT_DOUBLE_EQ(r.m.at("true_negatives"), 5);
  EXPECT_DOUBLE_EQ(r.m.at("false_positives"), 1);
  EXPECT_DOUBLE_EQ(r.m.at("positives"), 4);
  EXPECT_DOUBLE_EQ(r.m.at("negatives"), 6);
  EXPECT_DOUBLE_EQ(r.m.at("samples"), 10);
  EXPECT_DOUBLE_EQ(r.m.at("precision_pct"), 75.0);
  EXPECT_DOUBLE_EQ(r.m.at("recall_pct"), 75.0);
  EXPECT_NEAR(r.m.at("true_negative_rate_pct"), 500.0 / 6, 1e-9);
  EXPECT_NEAR(r.m.at("average_precision_pct"), 62.5, 1e-9);
  ASSERT_EQ(r.per_frame.size(), 10u);
  EXPECT_DOUBLE_EQ(r.per_frame[3]->values.at("correct"), 0.0);
  EXPECT_DOUBLE_EQ(r.per_frame[4]->values.at("detected"), 1.0);
  EXPECT_DOUBLE_EQ(r.per_frame[5]->values.at("correct"), 1.0);
}

TEST(EvalDetection, PerfectDetectorScoresOneHundredPercent) {
  const Scores crops = evaluate("{mode: crops}", {{detected(1), crop_positive()}, {kNone, kNone}, {detected(2), crop_positive()}});
  EXPECT_DOUBLE_EQ(crops.m.at("recognition_rate_pct"), 100.0);
  EXPECT_DOUBLE_EQ(crops.m.at("average_precision_pct"), 100.0);
  const Detections truth = boxes({box(10, 10, 20, 20), box(50, 50, 8, 8)});
  const Scores frames = evaluate("{mode: frames}", {{boxes({box(50, 50, 8, 8, 0.5), box(10, 10, 20, 20, 0.9)}), truth},
                                                 {kNone, kNone}});
  EXPECT_DOUBLE_EQ(frames.m.at("precision_pct"), 100.0);
  EXPECT_DOUBLE_EQ(frames.m.at("recall_pct"), 100.0);
  EXPECT_DOUBLE_EQ(frames.m.at("average_precision_pct"), 100.0);
  EXPECT_DOUBLE_EQ(frames.m.at("ground_truth_objects"), 2);
  EXPECT_DOUBLE_EQ(frames.m.at("samples"), 2);
}

// One truth box, two exact detections (0.9, 0.8): the second is a duplicate, a false positive.
// Precision 1/2, recall 1. AP: the only hit is at rank 1 with precision 1 -> 100 %.
TEST(EvalDetection, DuplicateIsAFalsePositive) {
  const Scores r = evaluate("{}", {{boxes({box(0, 0, 10, 10, 0.8), box(0, 0, 10, 10, 0.9)}), boxes({box(0, 0, 10, 10)})}});
  EXPECT_DOUBLE_EQ(r.m.at("true_positives"), 1);
  EXPECT_DOUBLE_EQ(r.m.at("false_positives"), 1);
  EXPECT_DOUBLE_EQ(r.m.at("precision_pct"), 50.0);
  EXPECT_DOUBLE_EQ(r.m.at("recall_pct"), 100.0);
  EXPECT_DOUBLE_EQ(r.m.at("average_precision_pct"), 100.0);
  EXPECT_DOUBLE_EQ(r.per_frame.at(0)->values.at("false_positives"), 1);
}

// Greedy by score: the 0.9 detection (IoU 0.6 with the truth) claims it before the 0.5 one
// (IoU 1), which becomes the false positive. Ranked T, F -> AP 100 %; the other way round it
// would be F, T -> AP 50 %.
// IoU of (0, 0, 10, 10) and (0, 0, 10, 6): 60 / 100 = 0.6.
TEST(EvalDetection, MatchingIsGreedyByScore) {
  const Scores r = evaluate("{}", {{boxes({box(0, 0, 10, 10, 0.5), box(0, 0, 10, 6, 0.9)}), boxes({box(0, 0, 10, 10)})}});
  EXPECT_DOUBLE_EQ(r.m.at("true_positives"), 1);
  EXPECT_DOUBLE_EQ(r.m.at("false_positives"), 1);
  EXPECT_DOUBLE_EQ(r.m.at("average_precision_pct"), 100.0);
}

// Two frames, 2 truth boxes in all. Ranked over the run: 0.9 hit (frame 0), 0.8 miss (frame 1, no
// overlap), 0.7 hit (frame 1). Precision 2/3, recall 1. Precisions at the ranks 1, 1/2, 2/3; made
// non-increasing from the right 1, 2/3, 2/3; hits at ranks 1 and 3: AP = (1 + 2/3) / 2 = 83.33 %
// (the uninterpolated sum (1 + 2/3) / 2 is the same here; the interpolation matters when a
// precision rises after a miss, see the next test).
TEST(EvalDetection, AveragePrecisionRanksAcrossFrames) {
  const Scores r = evaluate("{}", {{boxes({box(0, 0, 10, 10, 0.9)}), boxes({box(0, 0, 10, 10)})},
                                {boxes({box(50, 50, 10, 10, 0.8), box(20, 20, 10, 10, 0.7)}), boxes({box(20, 20, 10, 10)})}});
  EXPECT_NEAR(r.m.at("precision_pct"), 200.0 / 3, 1e-9);
  EXPECT_DOUBLE_EQ(r.m.at("recall_pct"), 100.0);
  EXPECT_NEAR(r.m.at("average_precision_pct"), 250.0 / 3, 1e-9);
  EXPECT_DOUBLE_EQ(r.m.at("detections"), 3);
}

// Ranked F, T, F, T, T against 4 objects (one never detected): precisions at the hits 1/2, 2/4,
// 3/5 -> interpolated 3/5, 3/5, 3/5 (the later, higher precision lifts the earlier hits);
// AP = (3/5 + 3/5 + 3/5) / 4 = 45 %; without interpolation it would be (1/2 + 1/2 + 3/5) / 4 = 40 %.
TEST(EvalDetection, AveragePrecisionIsInterpolatedAndCountsMissedObjects) {
  const Detections truth = boxes({box(0, 0, 10, 10), box(20, 0, 10, 10), box(40, 0, 10, 10), box(60, 0, 10, 10)});
  const Scores r = evaluate("{}", {{boxes({box(100, 100, 5, 5, 0.95), box(0, 0, 10, 10, 0.9), box(100, 120, 5, 5, 0.85),
                                        box(20, 0, 10, 10, 0.8), box(40, 0, 10, 10, 0.7)}),
                                 truth}});
  EXPECT_NEAR(r.m.at("average_precision_pct"), 45.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.m.at("recall_pct"), 75.0);
  EXPECT_DOUBLE_EQ(r.m.at("precision_pct"), 60.0);
  EXPECT_DOUBLE_EQ(r.m.at("false_negatives"), 1);
}

// Truth (0, 0, 10, 10), detection (5, 0, 10, 10): intersection 50, union 150, IoU 1/3.
TEST(EvalDetection, IouThreshold) {
  const std::vector<std::pair<Detections, Detections>> frame = {{boxes({box(5, 0, 10, 10)}), boxes({box(0, 0, 10, 10)})}};
  const Scores strict = evaluate("{}", frame);
  EXPECT_DOUBLE_EQ(strict.m.at("true_positives"), 0);
  EXPECT_DOUBLE_EQ(strict.m.at("false_positives"), 1);
  EXPECT_DOUBLE_EQ(strict.m.at("false_negatives"), 1);
  EXPECT_DOUBLE_EQ(strict.m.at("average_precision_pct"), 0.0);
  EXPECT_DOUBLE_EQ(evaluate("{iou: 0.33}", frame).m.at("true_positives"), 1);
  EXPECT_DOUBLE_EQ(evaluate("{iou: 0.34}", frame).m.at("true_positives"), 0);
}

// mean_iou / min_iou over the true positives only. Frame 0: (0, 0, 10, 10) on itself, IoU 1.
// Frame 1: (2, 0, 10, 10) on (0, 0, 10, 10): intersection 80, union 120, IoU 2/3; the false
// positive (50, 50, 10, 10) and the missed (80, 0, 10, 10) add nothing. Mean (1 + 2/3) / 2 = 5/6.
TEST(EvalDetection, IouOfTheTruePositives) {
  const Scores r = evaluate("{}", {{boxes({box(0, 0, 10, 10)}), boxes({box(0, 0, 10, 10)})},
                                {boxes({box(2, 0, 10, 10, 0.9), box(50, 50, 10, 10, 0.8)}),
                                 boxes({box(0, 0, 10, 10), box(80, 0, 10, 10)})}});
  EXPECT_DOUBLE_EQ(r.m.at("true_positives"), 2);
  EXPECT_NEAR(r.m.at("mean_iou"), 5.0 / 6, 1e-12);
  EXPECT_NEAR(r.m.at("min_iou"), 2.0 / 3, 1e-12);
}

TEST(EvalDetection, MatchLabels) {
  const std::vector<std::pair<Detections, Detections>> frame = {
      {boxes({box(0, 0, 10, 10, 1, 1)}), boxes({box(0, 0, 10, 10, 1, 0)})}};
  EXPECT_DOUBLE_EQ(evaluate("{}", frame).m.at("true_positives"), 1);
  EXPECT_DOUBLE_EQ(evaluate("{match_labels: true}", frame).m.at("true_positives"), 0);
}

// Ratios with a zero denominator have no value (NaN, null in metrics.json): never 0 or 100, and
// present, so a run that scored nothing cannot pass for one that was not asked for the figure.
TEST(EvalDetection, UndefinedRatiosHaveNoValue) {
  const auto no_value = [](const Scores& s, const char* name) {
    return s.m.count(name) == 1 && std::isnan(s.m.at(name));
  };
  const Scores nothing = evaluate("{}", {{kNone, kNone}});
  EXPECT_TRUE(no_value(nothing, "precision_pct"));
  EXPECT_TRUE(no_value(nothing, "recall_pct"));
  EXPECT_TRUE(no_value(nothing, "average_precision_pct"));
  EXPECT_TRUE(no_value(nothing, "mean_iou"));
  EXPECT_TRUE(no_value(nothing, "min_iou"));
  const Scores missed = evaluate("{}", {{kNone, boxes({box(0, 0, 4, 4)})}});
  EXPECT_TRUE(no_value(missed, "precision_pct"));
  EXPECT_DOUBLE_EQ(missed.m.at("recall_pct"), 0.0);
  EXPECT_DOUBLE_EQ(missed.m.at("average_precision_pct"), 0.0);
  const Scores negatives = evaluate("{mode: crops}", {{kNone, kNone}});
  EXPECT_DOUBLE_EQ(negatives.m.at("recognition_rate_pct"), 100.0);
  EXPECT_TRUE(no_value(negatives, "recall_pct"));
}

TEST(EvalDetection, BadInputAndParameters) {
  std::string message = error_of([&] {
    evaluate("{}", {{boxes({}, {32, 32}), boxes({}, {64, 48})}});
  });
  EXPECT_NE(message.find("frame 0: the detections are for a 32x32 image, the truth for 64x48"), std::string::npos)
      << message;
  message = error_of([&] { evaluate("{}", {{boxes({box(0, 0, -1, 3)}), kNone}}); });
  EXPECT_NE(message.find("frame 0: detection box 0"), std::string::npos) << message;
  ScratchDir dir;
  for (const char* params : {"{iou: 0}", "{iou: 1.5}", "{mode: boxes}"}) {
    message = error_of([&] { make_stage(std::string("stage: eval.detection\nparams: ") + params + "\n", dir.path()); });
    EXPECT_FALSE(message.empty()) << params;
  }
  message = error_of([&] { make_stage("stage: eval.detection\nparams: {iou: 0}\n", dir.path()); });
  EXPECT_NE(message.find("must be greater than 0"), std::string::npos) << message;
}

}  // namespace
