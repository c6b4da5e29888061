// detect.dnn through the one-stage harness, on tiny networks the tests build themselves (no weights
// can be downloaded): a Darknet cfg + .weights written here in Darknet's binary format, and an ONNX
// network written by make_tiny_onnx.py (python3-onnx). Both are chosen so that every output is
// known in closed form; the bounds are float32 rounding (1e-4 on scores, 1e-3 px on boxes).
//
// The Darknet network: [net] 64x64x3 → 1x1 [convolutional], stride 16 (it samples the top-left
// pixel of each 16x16 cell of a 4x4 grid), 14 filters = 2 anchors x (5 + 2 classes), linear →
// [yolo] mask 0,1, anchors 16x16 and 32x32. Zero weights on tx, ty give sigmoid(0) = 0.5: the box
// centre is the cell centre. Per anchor a: tw = ln 2 for a = 0 (w = 2·16 = 32 px), th = 0
// (h = 16 px); a = 1: w = h = 32. Objectness logit 16·R - 12 (a = 0) or 16·R - 13 (a = 1);
// class 0 logit 16·G - 8, class 1 logit 16·B - 8 (R, G, B in 0..1 after scale 1/255, swap_rb).
// A yellow cell (R = G = 1) thus scores sigmoid(4)·sigmoid(8) = 0.98168 for class 0 with
// anchor 0 and sigmoid(3)·sigmoid(8) = 0.95225 with anchor 1; the two boxes share a centre and
// overlap with IoU (32·16)/(32·32) = 0.5, so NMS at 0.4 keeps one, at 0.6 both.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "../../stage_test_support.hpp"
#include "tiny_networks.hpp"
#include "yolov3_tiny_layout.hpp"

using visionpipe::Detection;
using visionpipe::Detections;
using visionpipe::Image;
using vp_test::error_of;
using vp_test::make_stage;
using vp_test::ScratchDir;
using vp_test::write_darknet_weights;
using vp_test::write_tiny_darknet;
using vp_test::write_tiny_darknet_with_batch_norm;
using vp_test::write_tiny_onnx;

namespace {

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

const double kScoreAnchor0 = sigmoid(4) * sigmoid(8);  // yellow / magenta cell, anchor 0
const double kScoreAnchor1 = sigmoid(3) * sigmoid(8);  // the same cell, anchor 1

// 64x64 black image with 16x16 cells painted (BGR colours).
cv::Mat grid_image(const std::vector<std::pair<cv::Point, cv::Scalar>>& cells, int cell = 16, cv::Size size = {64, 64}) {
  cv::Mat image(size, CV_8UC3, cv::Scalar::all(0));
  for (const auto& [c, colour] : cells) cv::rectangle(image, cv::Rect(c.x * cell, c.y * cell, cell, cell), colour, cv::FILLED);
  return image;
}

const cv::Scalar kYellow(0, 255, 255), kMagenta(255, 0, 255);

std::vector<Detection> detect_once(const std::string& params, const cv::Mat& image, const ScratchDir& dir) {
  auto h = make_stage("stage: detect.dnn\nparams: " + params + "\n", dir.path());
  h.push("image", Image{image, "cam0"});
  h.run_frame();
  const auto out = h.outputs_as<Detections>("detections");
  EXPECT_EQ(out.size(), 1u);
  if (out.empty()) return {};
  EXPECT_EQ(out[0]->camera, "cam0");
  EXPECT_EQ(out[0]->image_size, image.size());
  return out[0]->items;
}

void expect_box(const Detection& d, double x, double y, double w, double h) {
  EXPECT_NEAR(d.box.x, x, 1e-3);
  EXPECT_NEAR(d.box.y, y, 1e-3);
  EXPECT_NEAR(d.box.width, w, 1e-3);
  EXPECT_NEAR(d.box.height, h, 1e-3);
}

const std::string kDarknet = "{model: tiny.cfg, weights: tiny.weights, input_width: 64, input_height: 64";

}  // namespace

TEST(DnnDarknet, DecodesAnchorsScoresClassesAndSuppressesTheOverlappingAnchor) {
  ScratchDir dir;
  write_tiny_darknet(dir);
  const cv::Mat image = grid_image({{{1, 1}, kYellow}, {{2, 2}, kMagenta}});
  const auto d = detect_once(kDarknet + ", names: tiny.names, nms_threshold: 0.4}", image, dir);
  ASSERT_EQ(d.size(), 2u);
  // Cell (1, 1): centre (24, 24), anchor 0 box 32 x 16; SDK pixel convention (-0.5).
  for (const Detection& det : d) {
    EXPECT_NEAR(det.score, kScoreAnchor0, 1e-4);
    if (det.label == 0) {
      EXPECT_EQ(det.label_name, "ball");
      expect_box(det, 24 - 16 - 0.5, 24 - 8 - 0.5, 32, 16);
    } else {
      EXPECT_EQ(det.label, 1);
      EXPECT_EQ(det.label_name, "robot");
      expect_box(det, 40 - 16 - 0.5, 40 - 8 - 0.5, 32, 16);
    }
  }
  EXPECT_NE(d[0].label, d[1].label);
}

TEST(DnnDarknet, NmsAboveTheAnchorsIouKeepsBothSortedByScore) {
  ScratchDir dir;
  write_tiny_darknet(dir);
  const cv::Mat image = grid_image({{{1, 1}, kYellow}});
  const auto d = detect_once(kDarknet + ", nms_threshold: 0.6}", image, dir);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NEAR(d[0].score, kScoreAnchor0, 1e-4);
  expect_box(d[0], 7.5, 15.5, 32, 16);
  EXPECT_NEAR(d[1].score, kScoreAnchor1, 1e-4);
  expect_box(d[1], 7.5, 7.5, 32, 32);  // anchor 1: 32 x 32 around (24, 24)
  EXPECT_EQ(d[0].label_name, "0");     // no names file: the index
  // Without suppression only the threshold on the score separates the anchors.
  const auto strict = detect_once(kDarknet + ", nms_threshold: 1, score_threshold: 0.97}", image, dir);
  ASSERT_EQ(strict.size(), 1u);
  EXPECT_NEAR(strict[0].score, kScoreAnchor0, 1e-4);
}

// A runtime profile changes the thresholds between frames (a detector threshold per medium): the
// same stage, the network loaded once, gives both anchors' boxes, then only the stronger one, then
// both again; the other parameters are fixed and refused.
TEST(DnnDarknet, ReconfiguredThresholdsApplyFromTheNextFrame) {
  ScratchDir dir;
  write_tiny_darknet(dir);
  const cv::Mat image = grid_image({{{1, 1}, kYellow}});
  auto h = make_stage("stage: detect.dnn\nparams: " + kDarknet + ", nms_threshold: 1, score_threshold: 0.5}\n", dir.path());
  std::vector<size_t> counts;
  for (const std::string& profile : {"", "{score_threshold: 0.97}", "{score_threshold: 0.5}", "{nms_threshold: 0.4}"}) {
    if (!profile.empty()) h.reconfigure(profile);
    h.push("image", Image{image, "cam0"});
    h.run_frame();
  }
  const auto out = h.outputs_as<Detections>("detections");
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0]->items.size(), 2u);
  ASSERT_EQ(out[1]->items.size(), 1u);
  EXPECT_NEAR(out[1]->items[0].score, kScoreAnchor0, 1e-4);
  EXPECT_EQ(out[2]->items.size(), 2u);
  EXPECT_EQ(out[3]->items.size(), 1u) << "nms 0.4 suppresses the overlapping anchor";
  const std::string message = error_of([&] { h.reconfigure("{input_width: 32}"); });
  EXPECT_NE(message.find("input_width"), std::string::npos) << message;
}

TEST(DnnDarknet, NmsOverAllClassesLetsBoxesOfOneClassSuppressAnother) {
  ScratchDir dir;
  write_tiny_darknet(dir);
  // Yellow cell (1, 1) = A, class 0; a slightly darker magenta (R = B = 240) at (2, 1) = B, class 1.
  // Anchor-0 boxes of A and B: IoU 256 / 768 = 1/3; A0 vs B1 (32 x 32): 256 / 1280 = 0.2.
  const cv::Mat image = grid_image({{{1, 1}, kYellow}, {{2, 1}, cv::Scalar(240, 0, 240)}});
  const double r = 240.0 / 255.0;
  // Its blue is 240 too: class-1 logit 16·r - 8.
  const double b0 = sigmoid(16 * r - 12) * sigmoid(16 * r - 8), b1 = sigmoid(16 * r - 13) * sigmoid(16 * r - 8);
  // Per class at 0.3: each class keeps its anchor-0 box.
  const auto per_class = detect_once(kDarknet + ", nms_threshold: 0.3}", image, dir);
  ASSERT_EQ(per_class.size(), 2u);
  EXPECT_NEAR(per_class[0].score, kScoreAnchor0, 1e-4);
  EXPECT_NEAR(per_class[1].score, b0, 1e-4);
  expect_box(per_class[1], 40 - 16 - 0.5, 24 - 8 - 0.5, 32, 16);
  // Over all classes: A0 (best) suppresses B0 (1/3 > 0.3) and A1 (0.5); B1 overlaps A0 by 0.2 only.
  const auto global = detect_once(kDarknet + ", nms_threshold: 0.3, nms_per_class: false}", image, dir);
  ASSERT_EQ(global.size(), 2u);
  EXPECT_EQ(global[0].label, 0);
  EXPECT_NEAR(global[0].score, kScoreAnchor0, 1e-4);
  EXPECT_EQ(global[1].label, 1);
  EXPECT_NEAR(global[1].score, b1, 1e-4);
  expect_box(global[1], 40 - 16 - 0.5, 24 - 16 - 0.5, 32, 32);
  // max_detections keeps the best.
  const auto one = detect_once(kDarknet + ", nms_threshold: 0.3, max_detections: 1}", image, dir);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].label, 0);
}

TEST(DnnDarknet, BatchNormalisedLayersLoadAndTheirWeightsAreCounted) {
  ScratchDir dir;
  write_tiny_darknet_with_batch_norm(dir);
  const cv::Mat image = grid_image({{{1, 1}, kYellow}});
  // Batch norm divides by sqrt(variance + epsilon), epsilon <= 1e-5: logits change by < 2e-4.
  // 77 values: 3 x 4 batch-norm values + 3 x 3 weights, then the 14 + 14 x 3 of the yolo conv.
  const auto d = detect_once("{model: bn.cfg, weights: bn.weights, input_width: 64, input_height: 64}", image, dir);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d[0].score, kScoreAnchor0, 1e-4);
  expect_box(d[0], 7.5, 15.5, 32, 16);
  auto h = make_stage("stage: detect.dnn\nparams: {model: bn.cfg, weights: bn_short.weights}\n", dir.path());
  h.push("image", Image{image, "cam0"});
  const std::string e = error_of([&] { h.run_frame(); });
  EXPECT_NE(e.find("holds 76 values but"), std::string::npos) << e;
  EXPECT_NE(e.find("needs 77"), std::string::npos) << e;
}

TEST(DnnDarknet, OutputsOfSeveralYoloHeadsAreDecodedAndSuppressedTogether) {
  ScratchDir dir;
  vp_test::write_two_head_darknet(dir);
  // Yellow pixels 32..47: head A's cell (2, 2) → A0 = 32 x 16 around (40, 40); head B samples
  // pixel (32, 32) for its cell (1, 1) → B2 = 48 x 48 around (48, 48), clipped by the image to
  // 24..64 (40 x 40); both score sigmoid(4)·sigmoid(8). NMS sees the clipped boxes: A0 lies inside
  // B2, IoU 512 / 1600 = 0.32, so both stay at 0.4; A1 (IoU 0.5 with A0) and B3 (64 x 64 clipped
  // to 16..64, IoU 0.69 with B2) go.
  const cv::Mat image = grid_image({{{2, 2}, kYellow}});
  const auto d = detect_once("{model: heads.cfg, weights: heads.weights, input_width: 64, input_height: 64, "
                             "nms_threshold: 0.4}",
                             image, dir);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NEAR(d[0].score, kScoreAnchor0, 1e-4);
  EXPECT_NEAR(d[1].score, kScoreAnchor0, 1e-4);
  // Equal scores keep the network's order: head A's output first.
  expect_box(d[0], 40 - 16 - 0.5, 40 - 8 - 0.5, 32, 16);
  expect_box(d[1], 48 - 24 - 0.5, 48 - 24 - 0.5, 40, 40);
  // Without suppression: 2 anchors x 2 heads, the weaker ones last; B3 clipped to 16..64.
  const auto all = detect_once("{model: heads.cfg, weights: heads.weights, input_width: 64, input_height: 64, "
                               "nms_threshold: 1}",
                               image, dir);
  ASSERT_EQ(all.size(), 4u);
  expect_box(all[3], 16 - 0.5, 16 - 0.5, 48, 48);
}

TEST(DnnDarknet, ScoresBelowTheYoloLayersThreshAreZeroedByOpenCv) {
  ScratchDir dir;
  write_tiny_darknet(dir);
  // G = 102/255 = 0.4: class-0 score sigmoid(4)·sigmoid(16·0.4 - 8) = 0.165, under the [yolo]
  // layer's default thresh (0.2 in OpenCV's importer), which zeroes it before detect.dnn sees it,
  // whatever score_threshold says. With thresh=0.1 in the cfg it comes through.
  const cv::Mat image = grid_image({{{1, 1}, cv::Scalar(0, 102, 255)}});
  const double score = sigmoid(4) * sigmoid(16 * 0.4 - 8);
  EXPECT_TRUE(detect_once(kDarknet + ", score_threshold: 0.1}", image, dir).empty());
  std::string cfg = vp_test::kTinyCfg;
  cfg += "thresh=0.1\n";
  vp_test::write_text(dir / "tiny.cfg", cfg);
  const auto d = detect_once(kDarknet + ", score_threshold: 0.1}", image, dir);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d[0].score, score, 1e-4);
}

TEST(DnnDarknet, YoloV3TinyLayoutLoadsRunsAndItsWeightsAreCounted) {
  ScratchDir dir;
  // The real layout (batch norm, maxpool stride 1, route, upsample, two heads) at a small input.
  vp_test::write_yolov3_tiny(dir.path(), 96);
  const std::uint64_t values = vp_test::yolov3_tiny_weight_count();
  ASSERT_EQ(values, 8858734u);
  cv::Mat image(96, 96, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(256));
  const std::string params =
      "{model: yolov3-tiny.cfg, weights: yolov3-tiny.weights, input_width: 96, input_height: 96, "
      "score_threshold: 0}";
  // Random weights: every box scores about sigmoid(0)², and all 3 x (3² + 6²) = 135 rows of the
  // two heads are decoded (the Region layer zeroes none: 0.25 > its thresh 0.2); NMS merges them.
  const auto d = detect_once(params, image, dir);
  EXPECT_FALSE(d.empty());
  for (const Detection& det : d) {
    EXPECT_GT(det.score, 0.2);
    EXPECT_LT(det.score, 0.3);
  }
  vp_test::write_yolov3_tiny(dir.path(), 96, 4);
  auto h = make_stage("stage: detect.dnn\nparams: " + params + "\n", dir.path());
  h.push("image", Image{image, "cam0"});
  const std::string e = error_of([&] { h.run_frame(); });
  EXPECT_NE(e.find("holds " + std::to_string(values - 1) + " values but"), std::string::npos) << e;
}

TEST(DnnDarknet, ClassFilterByIndexAndByName) {
  ScratchDir dir;
  write_tiny_darknet(dir);
  const cv::Mat image = grid_image({{{1, 1}, kYellow}, {{2, 2}, kMagenta}, {{0, 3}, kYellow}});
  const auto by_index = detect_once(kDarknet + ", classes: ['1']}", image, dir);
  ASSERT_EQ(by_index.size(), 1u);
  EXPECT_EQ(by_index[0].label, 1);
  expect_box(by_index[0], 23.5, 31.5, 32, 16);
  const auto by_name = detect_once(kDarknet + ", names: tiny.names, classes: [ball]}", image, dir);
  ASSERT_EQ(by_name.size(), 2u);
  for (const Detection& det : by_name) EXPECT_EQ(det.label_name, "ball");
  // Cell (0, 3): centre (8, 56); the 32-px box is clipped at the left edge (-0.5).
  bool clipped = false;
  for (const Detection& det : by_name)
    if (std::abs(det.box.y - 47.5) < 1e-3) {
      clipped = true;
      expect_box(det, -0.5, 47.5, 24, 16);
    }
  EXPECT_TRUE(clipped);
}

TEST(DnnDarknet, BoxesMapBackThroughStretchAndLetterbox) {
  ScratchDir dir;
  write_tiny_darknet(dir);
  // 128x128 stretched by 1/2: the 32-px block at (32, 32) is cell (1, 1); boxes double.
  const cv::Mat square = grid_image({{{1, 1}, kYellow}}, 32, {128, 128});
  const auto stretched = detect_once(kDarknet + "}", square, dir);
  ASSERT_EQ(stretched.size(), 1u);
  expect_box(stretched[0], 2 * 8 - 0.5, 2 * 16 - 0.5, 64, 32);
  // 128x64 letterboxed: scaled by 1/2 to 64x32, padded 16 rows above and below with grey 127
  // (objectness logit 16·127/255 - 12 < -4: no box there). Block x 32..63, y 0..31 lands on
  // cell (1, 1): net box x 8..40, y 16..32 → image x (8 - 0)·2, y (16 - 16)·2.
  cv::Mat wide(64, 128, CV_8UC3, cv::Scalar::all(0));
  cv::rectangle(wide, cv::Rect(32, 0, 32, 32), kYellow, cv::FILLED);
  const auto letterboxed = detect_once(kDarknet + ", resize: letterbox}", wide, dir);
  ASSERT_EQ(letterboxed.size(), 1u);
  expect_box(letterboxed[0], 16 - 0.5, -0.5, 64, 32);
  EXPECT_NEAR(letterboxed[0].score, kScoreAnchor0, 1e-4);
}

TEST(DnnDarknet, EmptyImageGivesNoDetectionsAndMetricsCount) {
  ScratchDir dir;
  write_tiny_darknet(dir);
  auto h = make_stage("stage: detect.dnn\nparams: " + kDarknet + "}\n", dir.path());
  h.push("image", Image{grid_image({}), "cam0"});
  h.run_frame();
  h.push("image", Image{grid_image({{{3, 0}, kYellow}}), "cam0"});
  h.run_frame();
  h.close();
  const auto out = h.outputs_as<Detections>("detections");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out[0]->items.empty());
  EXPECT_EQ(out[1]->items.size(), 1u);
  const auto m = h.metrics().values;
  EXPECT_EQ(m.at("frames_count"), 2);
  EXPECT_EQ(m.at("frames_with_detection_count"), 1);
  EXPECT_EQ(m.at("detections_count"), 1);
  EXPECT_GE(m.at("forward_ms_mean"), 0);
}

TEST(DnnOnnx, DecodesYoloRawRowsInInputPixels) {
  ScratchDir dir;
  write_tiny_onnx(dir / "tiny.onnx");
  vp_test::write_text(dir / "tiny.names", "ball\r\nrobot\r\n\r\n");  // CRLF and a trailing empty line
  // Yellow cell (1, 1): score 0.9·0.8 = 0.72, class 0; magenta cell (2, 3): 0.9·0.7 = 0.63,
  // class 1. Box 20 x 12 px around the cell centre (16·col + 8, 16·row + 8).
  const cv::Mat image = grid_image({{{1, 1}, kYellow}, {{2, 3}, kMagenta}});
  const auto d = detect_once("{model: tiny.onnx, input_width: 64, input_height: 64, names: tiny.names}", image, dir);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NEAR(d[0].score, 0.72, 1e-4);
  EXPECT_EQ(d[0].label, 0);
  EXPECT_EQ(d[0].label_name, "ball");
  expect_box(d[0], 24 - 10 - 0.5, 24 - 6 - 0.5, 20, 12);
  EXPECT_NEAR(d[1].score, 0.63, 1e-4);
  EXPECT_EQ(d[1].label, 1);
  EXPECT_EQ(d[1].label_name, "robot");
  expect_box(d[1], 40 - 10 - 0.5, 56 - 6 - 0.5, 20, 12);
  // The threshold sits between the two scores; a class filter drops the other one.
  EXPECT_EQ(detect_once("{model: tiny.onnx, input_width: 64, input_height: 64, score_threshold: 0.7}", image, dir)
                .size(),
            1u);
  const auto robots =
      detect_once("{model: tiny.onnx, input_width: 64, input_height: 64, names: tiny.names, classes: [robot]}", image, dir);
  ASSERT_EQ(robots.size(), 1u);
  EXPECT_EQ(robots[0].label, 1);
}

TEST(DnnOnnx, OutputShapeNotFittingTheDecodingIsAnError) {
  ScratchDir dir;
  write_tiny_onnx(dir / "map.onnx", "4d");
  auto h = make_stage("stage: detect.dnn\nparams: {model: map.onnx, input_width: 64, input_height: 64}\n", dir.path());
  h.push("image", Image{grid_image({}), "cam0"});
  const std::string e = error_of([&] { h.run_frame(); });
  EXPECT_NE(e.find("shape [1, 7, 4, 4]"), std::string::npos) << e;
  EXPECT_NE(e.find("yolo_raw"), std::string::npos) << e;
}

TEST(DnnOnnx, InputSizeTheNetworkCannotTakeIsAnError) {
  ScratchDir dir;
  write_tiny_onnx(dir / "tiny.onnx");
  // The ONNX graph's Reshape fixes a 4x4 grid: a 128x128 input gives 8x8 and cannot be reshaped.
  auto h = make_stage("stage: detect.dnn\nparams: {model: tiny.onnx, input_width: 128, input_height: 128}\n", dir.path());
  h.push("image", Image{grid_image({}), "cam0"});
  const std::string e = error_of([&] { h.run_frame(); });
  EXPECT_NE(e.find("frame 0"), std::string::npos) << e;
  EXPECT_NE(e.find("128x128"), std::string::npos) << e;
}

TEST(DnnParams, RejectedAtValidation) {
  ScratchDir dir;
  struct Case {
    const char* params;
    const char* expected;
  };
  const Case cases[] = {
      {"{model: net.txt}", "must be a Darknet .cfg or an .onnx"},
      {"{model: net.cfg}", "needs its .weights"},
      {"{model: net.onnx, weights: net.weights}", "holds its own weights"},
      {"{model: net.onnx, classes: [ball]}", "needs a names file"},
      {"{model: net.onnx, classes: ['']}", "empty"},
      {"{model: net.onnx, mean: [0, 0]}", "exactly 3"},
      {"{model: net.onnx, score_threshold: 1.5}", "score_threshold"},
      {"{model: net.onnx, decoding: ssd}", "yolo_raw"},
      {"{model: net.onnx, resize: crop}", "letterbox"},
      {"{weights: net.weights}", "model"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of([&] { make_stage(std::string("stage: detect.dnn\nparams: ") + c.params + "\n", dir.path()); });
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.params << ": " << e;
  }
}

TEST(DnnFiles, MissingUnreadableAndInconsistentFilesAreClearErrors) {
  ScratchDir dir;
  write_tiny_darknet(dir);
  vp_test::write_text(dir / "three.names", "ball\nrobot\nhuman\n");
  vp_test::write_text(dir / "gap.names", "ball\n\nrobot\n");
  vp_test::write_text(dir / "garbage.cfg", "this is not a darknet cfg\n[convolutional]\nfilters=banana\n");
  write_darknet_weights(dir / "short.weights", 8);
  struct Case {
    std::string params;
    std::string expected;
  };
  const Case cases[] = {
      {"{model: missing.cfg, weights: tiny.weights}", "model file '" + (dir / "missing.cfg").string() + "' does not exist"},
      {"{model: tiny.cfg, weights: missing.weights}", "weights file '" + (dir / "missing.weights").string() + "' does not exist"},
      {"{model: tiny.cfg, weights: tiny.weights, names: missing.names}", "names file"},
      {"{model: tiny.cfg, weights: tiny.weights, names: gap.names}", "line 2 is empty"},
      {"{model: garbage.cfg, weights: tiny.weights}", "could not load Darknet model"},
      {"{model: tiny.cfg, weights: short.weights}", "holds 54 values but"},
      {"{model: tiny.cfg, weights: tiny.cfg}", "with weights '" + (dir / "tiny.cfg").string() + "'"},  // not a .weights
      {"{model: tiny.cfg, weights: tiny.weights, names: tiny.names, classes: ['5']}",
       "index 5 is out of range of names file"},
      {"{model: tiny.cfg, weights: tiny.weights, names: tiny.names, classes: [goal]}", "'goal' is not a class"},
      // Found only once the network runs: its class count.
      {"{model: tiny.cfg, weights: tiny.weights, names: three.names}", "scores 2 classes but names file"},
      {"{model: tiny.cfg, weights: tiny.weights, classes: ['2']}", "out of range of the network's 2 classes"},
      {"{model: tiny.cfg, weights: tiny.weights}", ""},  // control: the same stage without a fault runs
  };
  for (const Case& c : cases) {
    auto h = make_stage("stage: detect.dnn\nparams: " + c.params + "\n", dir.path());
    h.push("image", Image{grid_image({}), "cam0"});
    if (c.expected.empty()) {
      EXPECT_NO_THROW(h.run_frame()) << c.params;
      continue;
    }
    const std::string e = error_of([&] { h.run_frame(); });
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.params << ": " << e;
  }
}

TEST(DnnImages, GreyIsConvertedAndNon8BitRejected) {
  ScratchDir dir;
  write_tiny_darknet(dir);
  // A white cell of a grey image: R = G = B = 1 after the conversion, so both classes score
  // sigmoid(4)·sigmoid(8); each row yields its best class (the first on a tie) and NMS keeps anchor 0.
  cv::Mat grey(64, 64, CV_8UC1, cv::Scalar(0));
  grey(cv::Rect(16, 16, 16, 16)).setTo(255);
  const auto d = detect_once(kDarknet + "}", grey, dir);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].label, 0);
  EXPECT_NEAR(d[0].score, kScoreAnchor0, 1e-4);
  expect_box(d[0], 7.5, 15.5, 32, 16);
  auto h = make_stage("stage: detect.dnn\nparams: " + kDarknet + "}\n", dir.path());
  h.push("image", Image{cv::Mat(64, 64, CV_16UC3, cv::Scalar::all(0)), "cam0"});
  const std::string e = error_of([&] { h.run_frame(); });
  EXPECT_NE(e.find("8-bit"), std::string::npos) << e;
}
