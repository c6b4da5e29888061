// HOG + Colour Names features, hogcn.train_svm and hogcn.detect_svm.
//
// Features are checked against dlib called directly (the HOG is dlib's; what is ours is the margin,
// the cell layout, the descriptor order and the window normalisation) and on inputs whose answer is
// known (a vertical edge, flat colours). The stages run through the one-stage harness on synthetic
// targets (synthetic_targets.hpp): an orange disc on a blue-green texture is separable, so a linear
// SVM should classify held-out crops almost perfectly; the bound is 95 % (the issue's), which
// leaves room for a few crops whose random lines mimic the rim.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <cmath>
#include <iostream>
#include <numeric>
#include <set>

#include <dlib/image_transforms/fhog.h>
#include <dlib/opencv/cv_image.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "../stage_test_support.hpp"
#include "color_names_table.hpp"
#include "detector.hpp"
#include "features.hpp"
#include "model.hpp"
#include "synthetic_targets.hpp"
#include "train_stage.hpp"

using visionpipe::Detection;
using visionpipe::Detections;
using visionpipe::Image;
using namespace visionpipe::hogcn;
using vp_hogcn_test::frame_with_target;
using vp_hogcn_test::target_crop;
using vp_hogcn_test::textured_background;
using vp_test::error_of;
using vp_test::make_stage;
using vp_test::ScratchDir;
namespace fs = std::filesystem;

namespace {

FeatureOptions options_for(FeatureSet set) {
  FeatureOptions o;
  o.features = set;
  return o;
}

const ColorNamesTable* table() { return &ColorNamesTable::derived(); }

// dlib's planar fhog of `image` padded by one cell of replicated border (what FeatureExtractor
// promises to compute), cell (r, c) = plane[k][r][c].
dlib::array<dlib::array2d<float>> dlib_reference(const cv::Mat& bgr, int cell) {
  cv::Mat padded;
  cv::copyMakeBorder(bgr, padded, cell, cell, cell, cell, cv::BORDER_REPLICATE);
  dlib::array<dlib::array2d<float>> planes;
  dlib::extract_fhog_features(dlib::cv_image<dlib::bgr_pixel>(padded), planes, cell);
  return planes;
}

Detections crop_truth(const cv::Mat& crop, bool positive) {
  Detections d;
  d.image_size = crop.size();
  if (positive) d.items.push_back({cv::Rect2d(0, 0, crop.cols, crop.rows), 1.0, 0, "robot"});
  return d;
}

Detections frame_truth(cv::Size size, const cv::Rect2d& box) {
  Detections d;
  d.image_size = size;
  d.items.push_back({box, 1.0, 0, "robot"});
  return d;
}

std::string train_yaml(const std::string& params) {
  return "stage: hogcn.train_svm\nparams: {" + params + "}\n";
}
std::string detect_yaml(const std::string& params) {
  return "stage: hogcn.detect_svm\nparams: {" + params + "}\n";
}

// Trains on crops: `count` positives and `count` negatives, alternating.
void train_on_crops(const fs::path& dir, const std::string& params, int count, unsigned seed0) {
  auto h = make_stage(train_yaml(params), dir);
  for (int i = 0; i < count; ++i) {
    const cv::Mat pos = target_crop(64, seed0 + 2 * i);
    h.push("image", Image{pos, "crop"});
    h.push("truth", crop_truth(pos, true));
    h.run_frame();
    const cv::Mat neg = textured_background({64, 64}, seed0 + 2 * i + 1);
    h.push("image", Image{neg, "crop"});
    h.push("truth", crop_truth(neg, false));
    h.run_frame();
  }
  h.close();
}

// Percentage of held-out crops classified correctly in whole_image mode.
double crop_recognition_pct(const fs::path& dir, const std::string& params, int count, unsigned seed0) {
  auto h = make_stage(detect_yaml(params + ", mode: whole_image"), dir);
  for (int i = 0; i < count; ++i) {
    h.push("image", Image{target_crop(64 + (i % 3) * 16, seed0 + 2 * i), "crop"});
    h.run_frame();
    h.push("image", Image{textured_background({64 + (i % 3) * 16, 64 + (i % 3) * 16}, seed0 + 2 * i + 1), "crop"});
    h.run_frame();
  }
  const auto out = h.outputs_as<Detections>("detections");
  int correct = 0;
  for (size_t k = 0; k < out.size(); ++k) correct += (!out[k]->items.empty()) == (k % 2 == 0);
  return 100.0 * correct / static_cast<double>(out.size());
}

}  // namespace

// --- features ------------------------------------------------------------------------------------

TEST(HogFeatures, ThirtyOneValuesPerCellEqualToDlibInOurLayout) {
  const cv::Mat image = textured_background({96, 80}, 5);
  FeatureExtractor extractor(options_for(FeatureSet::kHog), nullptr);
  CellGrid grid;
  extractor.compute_cells(image, grid);
  EXPECT_EQ(grid.rows, 10);
  EXPECT_EQ(grid.cols, 12);
  EXPECT_EQ(grid.channels, 31);
  const auto planes = dlib_reference(image, 8);
  ASSERT_EQ(planes.size(), 31u);
  ASSERT_EQ(planes[0].nr(), 10);
  ASSERT_EQ(planes[0].nc(), 12);
  double largest = 0;
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c)
      for (int k = 0; k < 31; ++k) {
        ASSERT_EQ(grid.cell(r, c)[k], planes[k][r][c]) << r << "," << c << "," << k;
        largest = std::max(largest, static_cast<double>(planes[k][r][c]));
      }
  EXPECT_GT(largest, 0.05);  // the texture has gradients: a grid of zeros would not test anything

  // The window descriptor: cells row-major, 31 each, read from the grid at the window's offset.
  std::vector<float> d(static_cast<size_t>(extractor.options().descriptor_length()));
  ASSERT_EQ(d.size(), 8u * 8u * 31u);
  extractor.window_descriptor(grid, 1, 3, d.data());
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 31; ++k) ASSERT_EQ(d[(i * 8 + j) * 31 + k], planes[k][1 + i][3 + j]);
}

TEST(HogFeatures, CropIsNormalisedToTheWindowBeforeHog) {
  const cv::Mat crop = textured_background({150, 110}, 9);
  FeatureExtractor extractor(options_for(FeatureSet::kHog), nullptr);
  const std::vector<float> d = extractor.crop_descriptor(crop);
  cv::Mat resized;
  cv::resize(crop, resized, {64, 64}, 0, 0, cv::INTER_AREA);
  const auto planes = dlib_reference(resized, 8);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 31; ++k) ASSERT_EQ(d[(i * 8 + j) * 31 + k], planes[k][i][j]);
}

TEST(HogFeatures, VerticalEdgeVotesForTheHorizontalGradientBin) {
  // Dark left half, bright right half: the gradient points along +x, orientation bin 0 — the
  // contrast-sensitive bin 0 and the contrast-insensitive bin 18 dominate the cells on the edge.
  cv::Mat image(64, 64, CV_8UC3, cv::Scalar::all(40));
  image.colRange(32, 64).setTo(cv::Scalar::all(200));
  FeatureExtractor extractor(options_for(FeatureSet::kHog), nullptr);
  CellGrid grid;
  extractor.compute_cells(image, grid);
  for (int r = 1; r < 7; ++r) {
    const float* v = grid.cell(r, 3);  // cell 3 covers x 24..31, next to the edge at 32
    EXPECT_EQ(std::max_element(v, v + 18) - v, 0) << "row " << r;
    EXPECT_EQ(std::max_element(v + 18, v + 27) - v, 18) << "row " << r;
    EXPECT_GT(v[0], 0.1f);
  }
  // Far from the edge there is no gradient at all.
  const float* flat = grid.cell(3, 0);
  EXPECT_LT(*std::max_element(flat, flat + 27), 1e-3f);
}

TEST(ColorNamesFeatures, HistogramsSumToOneAndNameFlatColours) {
  struct Case {
    cv::Scalar bgr;
    const char* name;
  };
  const Case cases[] = {{{0, 0, 255}, "red"},       {{255, 0, 0}, "blue"},      {{0, 0, 0}, "black"},
                        {{255, 255, 255}, "white"}, {{0, 255, 255}, "yellow"},  {{0, 200, 0}, "green"},
                        {{0, 140, 255}, "orange"},  {{128, 128, 128}, "grey"}};
  FeatureExtractor extractor(options_for(FeatureSet::kCn), table());
  for (const Case& c : cases) {
    const cv::Mat patch(64, 64, CV_8UC3, c.bgr);
    const std::vector<float> d = extractor.crop_descriptor(patch);
    ASSERT_EQ(d.size(), 64u * 11u);
    for (int cell = 0; cell < 64; ++cell) {
      const float* h = d.data() + cell * 11;
      // Each table row sums to 1 within the table's own tolerance, so does their mean.
      EXPECT_NEAR(std::accumulate(h, h + 11, 0.0), 1.0, kRowSumTolerance) << c.name;
      EXPECT_EQ(std::max_element(h, h + 11) - h, color_name_index(c.name))
          << c.name << ": " << color_name_labels()[std::max_element(h, h + 11) - h];
    }
  }
}

TEST(ColorNamesFeatures, CellHistogramIsTheMeanOfItsPixels) {
  // Left half of every cell red, right half blue: each histogram is the mean of the two rows.
  cv::Mat image(64, 64, CV_8UC3);
  for (int x = 0; x < 64; ++x) image.col(x).setTo(x % 8 < 4 ? cv::Scalar(0, 0, 255) : cv::Scalar(255, 0, 0));
  FeatureExtractor extractor(options_for(FeatureSet::kCn), table());
  const std::vector<float> d = extractor.crop_descriptor(image);
  const float* red = table()->probabilities(255, 0, 0);
  const float* blue = table()->probabilities(0, 0, 255);
  for (int cell = 0; cell < 64; ++cell)
    for (int k = 0; k < 11; ++k) EXPECT_NEAR(d[cell * 11 + k], 0.5f * (red[k] + blue[k]), 1e-5f);
}

TEST(Features, LengthsPerFeatureSetAndHogThenCnOrder) {
  const cv::Mat crop = target_crop(64, 3);
  FeatureExtractor hog(options_for(FeatureSet::kHog), nullptr), cn(options_for(FeatureSet::kCn), table()),
      both(options_for(FeatureSet::kHogCn), table());
  const auto h = hog.crop_descriptor(crop), c = cn.crop_descriptor(crop), b = both.crop_descriptor(crop);
  EXPECT_EQ(h.size(), 64u * 31u);
  EXPECT_EQ(c.size(), 64u * 11u);
  EXPECT_EQ(b.size(), 64u * 42u);
  // Eq. 1: W = [HOG, CNs].
  EXPECT_TRUE(std::equal(h.begin(), h.end(), b.begin()));
  EXPECT_TRUE(std::equal(c.begin(), c.end(), b.begin() + static_cast<long>(h.size())));
  FeatureOptions sixteen = options_for(FeatureSet::kHogCn);
  sixteen.cell_px = 16;
  EXPECT_EQ(FeatureExtractor(sixteen, table()).crop_descriptor(crop).size(), 16u * 42u);
}

TEST(Features, BoxDescriptorUsesTheFrameAroundTheBoxAsMargin) {
  // A box whose surroundings are inside the frame: the same as cutting the box plus one window
  // cell of context out of the frame and giving it to dlib unpadded.
  const cv::Mat frame = textured_background({200, 160}, 11);
  FeatureExtractor extractor(options_for(FeatureSet::kHog), nullptr);
  const cv::Rect2d box(40, 30, 96, 96);  // cell of the window = 12 frame px
  const std::vector<float> d = extractor.box_descriptor(frame, box);
  cv::Mat region;
  cv::resize(frame(cv::Rect(28, 18, 120, 120)), region, {80, 80}, 0, 0, cv::INTER_AREA);
  dlib::array<dlib::array2d<float>> planes;
  dlib::extract_fhog_features(dlib::cv_image<dlib::bgr_pixel>(region), planes, 8);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 31; ++k) ASSERT_EQ(d[(i * 8 + j) * 31 + k], planes[k][i][j]);
}

TEST(Nms, KeepsTheStrongestOfOverlappingWindows) {
  std::vector<ScoredWindow> w = {{{0, 0, 64, 64}, 1.0}, {{4, 4, 64, 64}, 2.0}, {{200, 0, 64, 64}, 0.5},
                                 {{8, 0, 64, 64}, 1.5}};
  const auto kept = non_maximum_suppression(w, 0.3, 10);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].score, 2.0);
  EXPECT_EQ(kept[1].score, 0.5);
  EXPECT_EQ(non_maximum_suppression(w, 1.0, 10).size(), 4u);
  EXPECT_EQ(non_maximum_suppression(w, 1.0, 3).size(), 3u);
  EXPECT_NEAR(intersection_over_union({0, 0, 10, 10}, {5, 0, 10, 10}), 50.0 / 150.0, 1e-12);
}

TEST(Scan, WindowScoresEqualTheirDescriptorsTimesTheWeights) {
  // The scan scores windows straight from the cell grid with re-laid weights; descriptors_of gives
  // the descriptors in the model's order. Both must agree on every level (float sums of 2688
  // products of values below 1: 1e-4 is far above their rounding, far below any real mismatch).
  LinearModel model;
  model.options = options_for(FeatureSet::kHogCn);
  model.color_names_source = table()->source();
  cv::RNG rng(3);
  model.weights.resize(static_cast<size_t>(model.options.descriptor_length()));
  for (float& w : model.weights) w = static_cast<float>(rng.uniform(-0.1, 0.1));
  model.bias = 0.25;
  SlidingWindowDetector detector(model, table());
  ScanOptions scan;
  scan.threshold = -100;
  scan.min_object_px = 40;  // the first level is enlarged
  const cv::Mat frame = frame_with_target({200, 150}, {90, 70}, 30, 8);
  const auto windows = detector.scan(frame, scan);
  ASSERT_GT(windows.size(), 100u);
  std::vector<ScoredWindow> sample;
  for (size_t i = 0; i < windows.size(); i += 37) sample.push_back(windows[i]);
  const auto descriptors = detector.descriptors_of(frame, scan, sample);
  std::set<int> levels;
  for (size_t i = 0; i < sample.size(); ++i) {
    EXPECT_NEAR(model.score(descriptors[i].data()), sample[i].score, 1e-4) << sample[i].box;
    levels.insert(sample[i].level);
  }
  EXPECT_GE(levels.size(), 3u);
  // A window's box maps back to its level's cell grid.
  const ScoredWindow& w = sample.back();
  EXPECT_NEAR(w.box.width, 40.0 * std::pow(1.2, w.level), 0.5);
}

// --- training and detection ---------------------------------------------------------------------

class CropClassification : public ::testing::TestWithParam<const char*> {};

TEST_P(CropClassification, SeparableSyntheticCropsAreRecognisedAtLeast95Percent) {
  ScratchDir dir;
  const std::string features = GetParam();
  train_on_crops(dir.path(), "model: m.json, random_negatives_per_frame: 0, C: 1, features: " + features, 60, 1000);
  ASSERT_TRUE(fs::exists(dir / "m.json"));
  const LinearModel model = LinearModel::load(dir / "m.json");
  EXPECT_EQ(model.training.at("positives"), 120);  // 60 crops + their mirror images
  EXPECT_EQ(model.training.at("negatives"), 60);
  EXPECT_EQ(model.label_name, "robot");
  EXPECT_GE(model.training.at("training_accuracy_pct"), 99.0);  // separable: the SVM fits it
  const double pct = crop_recognition_pct(dir.path(), "model: m.json, features: " + features, 50, 50000);
  EXPECT_GE(pct, 95.0) << features;
}

INSTANTIATE_TEST_SUITE_P(FeatureSets, CropClassification, ::testing::Values("hog", "hog+cn", "cn"),
                         [](const auto& info) {
                           return std::string(info.param) == "hog+cn" ? std::string("hog_cn") : std::string(info.param);
                         });

TEST(Detection, FindsTheTargetInAFrameAndNmsRemovesDuplicates) {
  ScratchDir dir;
  {
    auto h = make_stage(train_yaml("model: frames.json, random_negatives_per_frame: 6, mining_rounds: 1, seed: 3, mining_min_object_px: 48"),
                        dir.path());
    std::mt19937 random(17);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 40; ++i) {
      const double radius = 28 + 10 * u(random);
      const cv::Point2d centre(radius + u(random) * (320 - 2 * radius), radius + u(random) * (240 - 2 * radius));
      h.push("image", Image{frame_with_target({320, 240}, centre, radius, 100 + i), "cam"});
      h.push("truth", frame_truth({320, 240}, {centre.x - radius, centre.y - radius, 2 * radius, 2 * radius}));
      h.run_frame();
    }
    h.close();
    const auto metrics = h.metrics().values;
    EXPECT_EQ(metrics.at("positives_count"), 80);
    EXPECT_EQ(metrics.at("mining_rounds_count"), 1);
  }
  const cv::Point2d centre(190.0, 110.0);
  const double radius = 34;
  const cv::Rect2d truth(centre.x - radius, centre.y - radius, 2 * radius, 2 * radius);
  const cv::Mat frame = frame_with_target({320, 240}, centre, radius, 999);
  auto run = [&](const std::string& extra) {
    auto h = make_stage(detect_yaml("model: frames.json, min_object_px: 48, " + extra), dir.path());
    h.push("image", Image{frame, "cam"});
    h.run_frame();
    return *h.outputs_as<Detections>("detections").at(0);
  };
  const Detections with_nms = run("nms_threshold: 0.3");
  ASSERT_FALSE(with_nms.items.empty());
  EXPECT_GT(intersection_over_union(with_nms.items[0].box, truth), 0.5) << with_nms.items[0].box;
  EXPECT_EQ(with_nms.items[0].label_name, "robot");
  EXPECT_EQ(with_nms.items[0].label, 0);  // the default class index
  EXPECT_EQ(with_nms.camera, "cam");
  EXPECT_EQ(with_nms.image_size, frame.size());
  // Detections that would each count as a true positive (IoU > 0.5, VOC): more than one is a
  // duplicate. Windows on part of the target (IoU below 0.5) are a different matter, left to
  // training (mining) and to the threshold.
  auto on_target = [&](const Detections& d) {
    return std::count_if(d.items.begin(), d.items.end(),
                         [&](const Detection& x) { return intersection_over_union(x.box, truth) > 0.5; });
  };
  EXPECT_EQ(on_target(with_nms), 1);
  const Detections without_nms = run("nms_threshold: 1, max_detections: 10000");
  EXPECT_GT(on_target(without_nms), 1);  // the duplicates NMS removed
  for (size_t i = 0; i < with_nms.items.size(); ++i)
    for (size_t j = i + 1; j < with_nms.items.size(); ++j)
      EXPECT_LE(intersection_over_union(with_nms.items[i].box, with_nms.items[j].box), 0.3);
  // `label` gives every detection the class index the pipeline says they are (a scene's object
  // index, say), boxes unchanged.
  const Detections labelled = run("nms_threshold: 0.3, label: 7");
  ASSERT_EQ(labelled.items.size(), with_nms.items.size());
  for (size_t i = 0; i < labelled.items.size(); ++i) {
    EXPECT_EQ(labelled.items[i].label, 7);
    EXPECT_EQ(labelled.items[i].box, with_nms.items[i].box);
  }
}

TEST(Training, RandomBackgroundWindowsComeFromFramesNotFromWindowSizedCrops) {
  ScratchDir dir;
  auto h = make_stage(train_yaml("model: m.json, random_negatives_per_frame: 5, flip_positives: false"), dir.path());
  const cv::Mat frame = frame_with_target({320, 240}, {100, 100}, 34, 5);
  h.push("image", Image{frame, "cam"});
  h.push("truth", frame_truth(frame.size(), {66, 66, 68, 68}));
  h.run_frame();
  const cv::Mat crop = textured_background({64, 64}, 6);  // the whole-image negative only
  h.push("image", Image{crop, "crop"});
  h.push("truth", crop_truth(crop, false));
  h.run_frame();
  h.close();
  const auto m = h.metrics().values;
  EXPECT_EQ(m.at("positives_count"), 1);
  EXPECT_EQ(m.at("negatives_count"), 5 + 1);
  EXPECT_EQ(m.at("frames_count"), 2);
  EXPECT_EQ(m.at("descriptor_length"), 2688);
}

TEST(Model, RoundTripKeepsEverything) {
  ScratchDir dir;
  LinearModel m;
  m.options = options_for(FeatureSet::kHogCn);
  m.color_names_source = table()->source();
  m.label_name = "robot";
  m.weights.resize(static_cast<size_t>(m.options.descriptor_length()));
  for (size_t i = 0; i < m.weights.size(); ++i) m.weights[i] = std::sin(0.37 * static_cast<double>(i)) * 0.01f;
  m.bias = -0.123456789;
  m.training = {{"C", 0.5}, {"positives", 12}};
  m.save(dir / "model.json");
  const LinearModel r = LinearModel::load(dir / "model.json");
  EXPECT_EQ(r.options.features, FeatureSet::kHogCn);
  EXPECT_EQ(r.options.window_px, 64);
  EXPECT_EQ(r.options.cell_px, 8);
  EXPECT_EQ(r.weights, m.weights);
  EXPECT_EQ(r.bias, m.bias);
  EXPECT_EQ(r.label_name, "robot");
  EXPECT_EQ(r.color_names_source, m.color_names_source);
  EXPECT_EQ(r.training, m.training);
  EXPECT_EQ(vp_test::entries(dir.path()), std::vector<std::string>{"model.json"});  // no temporary left
}

// --- bad input -----------------------------------------------------------------------------------

namespace {

// A valid model file for features `features`, then `edit` applied to its JSON.
void write_model(const fs::path& file, FeatureSet features, const std::function<void(nlohmann::json&)>& edit) {
  LinearModel m;
  m.options = options_for(features);
  m.color_names_source = uses_cn(features) ? table()->source() : "";
  m.weights.assign(static_cast<size_t>(m.options.descriptor_length()), 0.0f);
  m.save(file);
  auto j = nlohmann::json::parse(vp_test::read_text(file));
  edit(j);
  vp_test::write_text(file, j.dump());
}

// What the executor gives open(); the tests that call a stage directly need nothing else.
class NoFramesContext final : public visionpipe::OpenContext {
 public:
  explicit NoFramesContext(fs::path dir) : dir_(std::move(dir)) {}
  const std::string& node_id() const override { return id_; }
  const fs::path& output_dir() const override { return dir_; }
  void log(visionpipe::LogLevel, std::string_view) const override {}
  void set_output_size(std::string_view, size_t) const override {}

 private:
  std::string id_ = "train";
  fs::path dir_;
};

// Runs one training frame (a negative crop), so that open() runs.
void run_one_training_frame(visionpipe::testing::StageHarness& h) {
  const cv::Mat neg = textured_background({64, 64}, 4);
  h.push("image", Image{neg, "crop"});
  h.push("truth", crop_truth(neg, false));
  h.run_frame();
}

std::string detect_open_error(const fs::path& dir, const std::string& params) {
  return error_of([&] {
    auto h = make_stage(detect_yaml(params), dir);
    h.push("image", Image{textured_background({128, 128}, 1), "cam"});
    h.run_frame();
  });
}

}  // namespace

TEST(BadInput, ModelOfAnotherVersionFormatOrFeatureSetIsRefusedNamingFileAndKey) {
  ScratchDir dir;
  write_model(dir / "v2.json", FeatureSet::kHogCn, [](auto& j) { j["version"] = 2; });
  auto e = detect_open_error(dir.path(), "model: v2.json");
  EXPECT_NE(e.find("v2.json"), std::string::npos) << e;
  EXPECT_NE(e.find("'version' is 2"), std::string::npos) << e;

  write_model(dir / "other.json", FeatureSet::kHogCn, [](auto& j) { j["format"] = "dlib.fhog_object_detector"; });
  e = detect_open_error(dir.path(), "model: other.json");
  EXPECT_NE(e.find("key 'format'"), std::string::npos) << e;

  write_model(dir / "hog.json", FeatureSet::kHog, [](auto&) {});
  e = detect_open_error(dir.path(), "model: hog.json, features: hog+cn");
  EXPECT_NE(e.find("hog.json"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'features' is hog but the stage's parameter features is hog+cn"), std::string::npos) << e;
  EXPECT_TRUE(detect_open_error(dir.path(), "model: hog.json, features: hog, cell_px: 16").find("key 'cell_px'") !=
              std::string::npos);

  write_model(dir / "table.json", FeatureSet::kCn, [](auto& j) { j["color_names_table"] = "/elsewhere/w2c.txt"; });
  e = detect_open_error(dir.path(), "model: table.json, features: cn");
  EXPECT_NE(e.find("key 'color_names_table'"), std::string::npos) << e;

  write_model(dir / "short.json", FeatureSet::kHog, [](auto& j) { j["weights"].erase(0); });
  e = detect_open_error(dir.path(), "model: short.json, features: hog");
  EXPECT_NE(e.find("key 'weights' has 1983 values, expected 1984"), std::string::npos) << e;

  write_model(dir / "nobias.json", FeatureSet::kHog, [](auto& j) { j.erase("bias"); });
  e = detect_open_error(dir.path(), "model: nobias.json, features: hog");
  EXPECT_NE(e.find("missing key 'bias'"), std::string::npos) << e;

  vp_test::write_text(dir / "broken.json", "{\"format\": ");
  e = detect_open_error(dir.path(), "model: broken.json");
  EXPECT_NE(e.find("broken.json' is not valid JSON"), std::string::npos) << e;
  e = detect_open_error(dir.path(), "model: missing.json");
  EXPECT_NE(e.find("cannot open model file"), std::string::npos) << e;
}

// Numbers out of their type's range are refused naming file and key, not converted: a version of
// 1e300 is no version (it used to read as -2147483648), a weight beyond a float's range is no weight.
TEST(BadInput, ModelNumbersOutOfRangeAreRefusedNamingFileAndKey) {
  ScratchDir dir;
  write_model(dir / "huge_version.json", FeatureSet::kHog, [](auto& j) { j["version"] = 1e300; });
  auto e = detect_open_error(dir.path(), "model: huge_version.json, features: hog");
  EXPECT_NE(e.find("huge_version.json"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'version' must be an integer"), std::string::npos) << e;
  EXPECT_EQ(e.find("-2147483648 "), std::string::npos) << e;

  write_model(dir / "fraction.json", FeatureSet::kHog, [](auto& j) { j["cell_px"] = 8.5; });
  e = detect_open_error(dir.path(), "model: fraction.json, features: hog");
  EXPECT_NE(e.find("key 'cell_px' must be an integer"), std::string::npos) << e;

  write_model(dir / "weight.json", FeatureSet::kHog, [](auto& j) { j["weights"][7] = 1e300; });
  e = detect_open_error(dir.path(), "model: weight.json, features: hog");
  EXPECT_NE(e.find("weight.json"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'weights' holds a non-finite value at index 7"), std::string::npos) << e;

  write_model(dir / "bias.json", FeatureSet::kHog, [](auto& j) { j["bias"] = "large"; });
  e = detect_open_error(dir.path(), "model: bias.json, features: hog");
  EXPECT_NE(e.find("key 'bias'"), std::string::npos) << e;
}

TEST(BadInput, EmptyTrainingSetOrOneClassWritesNoModel) {
  ScratchDir dir;
  {
    // No frame at all (an empty training folder): the harness opens a stage only with a frame, so
    // the stage is driven directly here, as the executor would: open, no process, close.
    TrainStage::Params params;
    params.model = (dir / "empty.json").string();
    TrainStage stage(params);
    stage.open(NoFramesContext(dir.path()));
    const auto e = error_of([&] { stage.close(); });
    EXPECT_NE(e.find("0 positive and 0 negative samples from 0 frames"), std::string::npos) << e;
    EXPECT_NE(e.find("no model written"), std::string::npos) << e;
  }
  {
    auto h = make_stage(train_yaml("model: positives_only.json"), dir.path());
    const cv::Mat pos = target_crop(64, 1);
    h.push("image", Image{pos, "crop"});
    h.push("truth", crop_truth(pos, true));
    h.run_frame();
    const auto e = error_of([&] { h.close(); });
    EXPECT_NE(e.find("negative images"), std::string::npos) << e;
  }
  EXPECT_TRUE(vp_test::entries(dir.path()).empty());
}

TEST(BadInput, TruthBoxSmallerThanAllowedStopsTrainingWithoutAModel) {
  ScratchDir dir;
  auto h = make_stage(train_yaml("model: m.json, min_positive_px: 16"), dir.path());
  const cv::Mat frame = textured_background({200, 100}, 2);
  h.push("image", Image{frame, "cam"});
  h.push("truth", frame_truth(frame.size(), {190, 10, 20, 20}));  // 10 px wide inside the image
  const auto e = error_of([&] { h.run_frame(); });
  EXPECT_NE(e.find("smaller than min_positive_px 16"), std::string::npos) << e;
  h.close();
  EXPECT_TRUE(vp_test::entries(dir.path()).empty());
}

// small_positives: skip leaves a sliver out of the positives (a robot the border cuts to 10 px),
// but its frame is no whole-image negative (it shows part of a robot) and the frame's random
// negatives still keep off it; the whole target of the other frame is trained on.
TEST(Training, SmallPositivesSkipLeavesSliversOutButNotAsNegatives) {
  ScratchDir dir;
  auto h = make_stage(train_yaml("model: m.json, min_positive_px: 16, small_positives: skip, "
                                 "random_negatives_per_frame: 0, flip_positives: false"),
                      dir.path());
  const cv::Mat sliver_frame = textured_background({200, 100}, 2);
  h.push("image", Image{sliver_frame, "cam"});
  h.push("truth", frame_truth(sliver_frame.size(), {190, 10, 20, 20}));  // 10 px wide inside the image
  h.run_frame();
  const cv::Mat frame = frame_with_target({320, 240}, {100, 100}, 34, 5);
  h.push("image", Image{frame, "cam"});
  h.push("truth", frame_truth(frame.size(), {66, 66, 68, 68}));
  h.run_frame();
  const cv::Mat crop = textured_background({64, 64}, 6);
  h.push("image", Image{crop, "crop"});
  h.push("truth", crop_truth(crop, false));
  h.run_frame();
  h.close();
  const auto m = h.metrics().values;
  EXPECT_EQ(m.at("small_positives_skipped_count"), 1);
  EXPECT_EQ(m.at("positives_count"), 1);
  EXPECT_EQ(m.at("negatives_count"), 1);  // the crop; not the sliver's frame
  EXPECT_TRUE(fs::exists(dir / "m.json"));
}

TEST(BadInput, SmallPositivesTakesOnlyErrorOrSkip) {
  ScratchDir dir;
  const auto e = error_of([&] { make_stage(train_yaml("model: m.json, small_positives: drop"), dir.path()); });
  EXPECT_NE(e.find("small_positives"), std::string::npos) << e;
}

TEST(BadInput, ImageSmallerThanTheWindowIsAnError) {
  ScratchDir dir;
  write_model(dir / "m.json", FeatureSet::kHogCn, [](auto&) {});
  auto h = make_stage(detect_yaml("model: m.json"), dir.path());
  h.push("image", Image{textured_background({63, 200}, 1), "cam"});
  const auto e = error_of([&] { h.run_frame(); });
  EXPECT_NE(e.find("63x200 image is smaller than the smallest window (min_object_px 64 px)"), std::string::npos) << e;
  EXPECT_NE(e.find("frame 0"), std::string::npos) << e;

  auto w = make_stage(detect_yaml("model: m.json, mode: whole_image"), dir.path());
  w.push("image", Image{cv::Mat(4, 40, CV_8UC3, cv::Scalar::all(9)), "cam"});
  EXPECT_NE(error_of([&] { w.run_frame(); }).find("smaller than one 8 px cell"), std::string::npos);
  w.push("image", Image{cv::Mat(20, 20, CV_16UC1, cv::Scalar::all(9)), "cam"});
  EXPECT_NE(error_of([&] { w.run_frame(); }).find("8-bit BGR"), std::string::npos);
}

TEST(BadInput, UnreadableColorNamesTableIsAnErrorForBothStages) {
  ScratchDir dir;
  vp_test::write_text(dir / "w2c.txt", "0 0 0 0.5 0.5\n");
  write_model(dir / "m.json", FeatureSet::kHogCn, [](auto&) {});
  for (const char* table_file : {"w2c.txt", "absent.txt"}) {
    const std::string param = std::string("color_names_table: ") + table_file;
    auto e = detect_open_error(dir.path(), "model: m.json, " + param);
    EXPECT_NE(e.find("parameter color_names_table"), std::string::npos) << e;
    EXPECT_NE(e.find(table_file), std::string::npos) << e;
    e = error_of([&] {
      auto h = make_stage(train_yaml("model: out.json, " + param), dir.path());
      run_one_training_frame(h);
    });
    EXPECT_NE(e.find("parameter color_names_table"), std::string::npos) << e;
  }
  EXPECT_FALSE(fs::exists(dir / "out.json"));
  // features: hog needs no table, so none is read.
  auto h = make_stage(train_yaml("model: out.json, features: hog, color_names_table: absent.txt"), dir.path());
  EXPECT_NO_THROW(run_one_training_frame(h));
  EXPECT_NE(error_of([&] { h.close(); }).find("0 positive and"), std::string::npos);  // opened fine
}

TEST(BadInput, ParametersAreCheckedBeforeAnythingRuns) {
  ScratchDir dir;
  auto e = error_of([&] { make_stage(train_yaml("model: m.json, window_px: 60"), dir.path()); });
  EXPECT_NE(e.find("must be a multiple of cell_px (8), got 60"), std::string::npos) << e;
  e = error_of([&] { make_stage(detect_yaml("model: m.json, min_object_px: 100, max_object_px: 50"), dir.path()); });
  EXPECT_NE(e.find("max_object_px"), std::string::npos) << e;
  e = error_of([&] { make_stage(detect_yaml("model: m.json, features: hog-cn"), dir.path()); });
  EXPECT_NE(e.find("did you mean hog+cn"), std::string::npos) << e;
  e = error_of([&] { make_stage(detect_yaml("model: m.json, label: -1"), dir.path()); });
  EXPECT_NE(e.find("label"), std::string::npos) << e;
  e = error_of([&] { make_stage(train_yaml("C: 1"), dir.path()); });
  EXPECT_NE(e.find("model"), std::string::npos) << e;
  e = error_of([&] {
    auto h = make_stage(train_yaml("model: metrics.json"), dir.path());
    run_one_training_frame(h);
  });
  EXPECT_NE(e.find("run's own metrics.json"), std::string::npos) << e;
}
