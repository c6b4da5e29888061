// sim.detection_samples: the generator directly (determinism, truth against the drawn pixels, water
// statistics) and the stage through the one-stage harness (ports, truth, counts, bad parameters).
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "../stage_test_support.hpp"
#include "detection_samples.hpp"

namespace {

using namespace visionpipe;
using namespace visionpipe::sim::detection;
using vp_test::ScratchDir;

bool same_bytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

GeneratorConfig crops(std::uint64_t seed, int size = 48) {
  GeneratorConfig c;
  c.seed = seed;
  c.crop_size = size;
  return c;
}

GeneratorConfig frames(std::uint64_t seed) {
  GeneratorConfig c;
  c.frames = true;
  c.width = 320;
  c.height = 240;
  c.seed = seed;
  c.max_targets = 4;
  return c;
}

TEST(DetectionSamples, SameSeedSameBytesAnyOrderAndThreadCount) {
  const DetectionSampleGenerator a(crops(1)), b(crops(1));
  const int threads = cv::getNumThreads();
  std::vector<cv::Mat> forward;
  for (std::uint64_t k = 0; k < 12; ++k) forward.push_back(a.render(k).image);
  cv::setNumThreads(1);
  for (std::uint64_t k = 12; k-- > 0;)  // backwards, on one thread, from a second generator
    EXPECT_TRUE(same_bytes(b.render(k).image, forward[k])) << "crop " << k;
  const DetectionSampleGenerator f1(frames(3));
  const cv::Mat frame_one_thread = f1.render(5).image;
  // Whether OpenCV really spreads the rows over two threads is the scheduler's business (on a busy
  // machine it may run them all on one); the bytes must be the same either way.
  cv::setNumThreads(2);
  EXPECT_TRUE(same_bytes(DetectionSampleGenerator(frames(3)).render(5).image, frame_one_thread))
      << "a frame rendered on 1 and on 2 threads";
  cv::setNumThreads(threads);
}

TEST(DetectionSamples, DifferentSeedOrIndexDiffers) {
  const DetectionSampleGenerator one(crops(1)), two(crops(2));
  int identical = 0;
  for (std::uint64_t k = 0; k < 20; ++k) {
    identical += same_bytes(one.render(k).image, two.render(k).image);
    identical += same_bytes(one.render(k).image, one.render(k + 1).image);
  }
  EXPECT_EQ(identical, 0);
}

TEST(DetectionSamples, PositiveFractionRespected) {
  // Labels come in blocks of 20 with round(20 p (b+1)) - round(20 p b) positives: any prefix of whole
  // blocks holds exactly round(n p) positives, and a block is shuffled, not a fixed pattern.
  for (double p : {0.0, 0.3, 0.55, 0.75, 1.0}) {
    GeneratorConfig c = crops(7, 16);
    c.samples = 1;
    c.positive_fraction = p;
    const DetectionSampleGenerator g(c);
    int positives = 0;
    const int n = 200;
    std::vector<bool> labels;
    for (int k = 0; k < n; ++k) {
      const RenderedSample s = g.render(static_cast<std::uint64_t>(k));
      positives += s.positive;
      labels.push_back(s.positive);
      // A positive crop shows exactly one robot; a negative one a negative kind (or nothing).
      if (s.positive) {
        ASSERT_EQ(s.objects.size(), 1u);
        EXPECT_EQ(s.objects[0].kind, ObjectKind::kRobot);
      } else if (s.negative == NegativeKind::kBackground) {
        EXPECT_TRUE(s.objects.empty());
      } else {
        ASSERT_EQ(s.objects.size(), 1u);
        EXPECT_NE(s.objects[0].kind, ObjectKind::kRobot);
      }
    }
    EXPECT_EQ(positives, static_cast<int>(std::lround(n * p))) << "positive_fraction " << p;
    if (p > 0 && p < 1) {
      int differing_blocks = 0;  // the shuffle differs between blocks
      for (int b = 1; b < n / 20; ++b)
        differing_blocks += !std::equal(labels.begin() + 20 * b, labels.begin() + 20 * b + 20, labels.begin());
      EXPECT_GT(differing_blocks, 5) << "positive_fraction " << p;
    }
  }
  // Another seed shuffles differently.
  GeneratorConfig c1 = crops(1, 16), c2 = crops(2, 16);
  c1.samples = c2.samples = 1;
  const DetectionSampleGenerator g1(c1), g2(c2);
  int differ = 0;
  for (std::uint64_t k = 0; k < 40; ++k) differ += g1.render(k).positive != g2.render(k).positive;
  EXPECT_GT(differ, 4);
}

TEST(DetectionSamples, NegativeKindsAllDrawn) {
  GeneratorConfig c = crops(4, 16);
  c.samples = 1;
  c.positive_fraction = 0;
  const DetectionSampleGenerator g(c);
  int seen[4] = {0, 0, 0, 0};
  for (std::uint64_t k = 0; k < 80; ++k) ++seen[static_cast<int>(g.render(k).negative)];
  for (int kind = 0; kind < 4; ++kind) EXPECT_GT(seen[kind], 8) << "negative kind " << kind << " (expected 20 of 80)";
  c.negatives = {NegativeKind::kFish};
  const DetectionSampleGenerator fish(c);
  for (std::uint64_t k = 0; k < 10; ++k) {
    const RenderedSample s = fish.render(k);
    ASSERT_EQ(s.objects.size(), 1u);
    EXPECT_EQ(s.objects[0].kind, ObjectKind::kFish);
  }
}

// Robots are discs: a pixel centre shows robot i exactly when it lies inside the circle (centre, r)
// (robots never overlap anything in frames). That is independent of the renderer's bookkeeping, so it
// checks both the drawn silhouette and the truth box derived from it.
TEST(DetectionSamples, FrameBoxesHoldTheDrawnRobots) {
  const DetectionSampleGenerator g(frames(11));
  int robots = 0;
  for (std::uint64_t k = 0; k < 8; ++k) {
    const RenderedSample s = g.render(k);
    const cv::Rect image(0, 0, s.image.cols, s.image.rows);
    for (size_t i = 0; i < s.objects.size(); ++i) {
      const SampleObject& o = s.objects[i];
      if (o.kind != ObjectKind::kRobot) continue;
      ++robots;
      ASSERT_TRUE(o.visible);
      EXPECT_EQ(o.box & image, o.box) << "frame " << k << ": box inside the image";
      int inside = 0, mismatched = 0, outside_box = 0;
      for (int v = 0; v < s.image.rows; ++v)
        for (int u = 0; u < s.image.cols; ++u) {
          const bool shows = s.object_index.at<std::int32_t>(v, u) == static_cast<int>(i);
          const double dx = u + 0.5 - o.centre.x, dy = v + 0.5 - o.centre.y;
          const bool in_disc = dx * dx + dy * dy < o.radius_px * o.radius_px;
          inside += shows;
          mismatched += shows != in_disc;
          outside_box += shows && !o.box.contains({u, v});
        }
      EXPECT_EQ(mismatched, 0) << "frame " << k << " robot " << i;
      EXPECT_EQ(outside_box, 0);
      // Tight: the box of a disc spans its diameter to within one pixel.
      EXPECT_NEAR(o.box.width, 2 * o.radius_px, 1.0);
      EXPECT_NEAR(o.box.x + o.box.width / 2.0, o.centre.x, 1.0);
      EXPECT_NEAR(o.box.y + o.box.height / 2.0, o.centre.y, 1.0);
      // The robot is what the image shows there: its pixels differ from the water around the box
      // (mean absolute difference of the mean colours > 3 grey levels, far above the noise of a mean).
      cv::Mat mask = (s.object_index == static_cast<int>(i));
      const cv::Scalar robot_mean = cv::mean(s.image, mask);
      const cv::Scalar all_mean = cv::mean(s.image);
      EXPECT_GT(std::abs(robot_mean[0] - all_mean[0]) + std::abs(robot_mean[1] - all_mean[1]) +
                    std::abs(robot_mean[2] - all_mean[2]),
                3.0);
      ASSERT_EQ(inside, cv::countNonZero(mask));
    }
  }
  EXPECT_GT(robots, 6) << "8 frames with 0..4 robots: about 16 expected";
}

struct WaterStats {
  double contrast = 0;   // mean over crops of the grey-level standard deviation
  double blue_minus_red = 0;
  double green_minus_blue = 0;
  double transmission = 0;
};

WaterStats stats_of(Water water) {
  GeneratorConfig c = crops(5, 32);
  c.positive_fraction = 1;
  c.waters = {water};
  const DetectionSampleGenerator g(c);
  WaterStats w;
  const int n = 40;
  for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(n); ++k) {
    const RenderedSample s = g.render(k);
    EXPECT_EQ(s.water, water);
    cv::Mat grey;
    cv::cvtColor(s.image, grey, cv::COLOR_BGR2GRAY);
    cv::Scalar mean, sd;
    cv::meanStdDev(grey, mean, sd);
    const cv::Scalar bgr = cv::mean(s.image);
    w.contrast += sd[0] / n;
    w.blue_minus_red += (bgr[0] - bgr[2]) / n;
    w.green_minus_blue += (bgr[1] - bgr[0]) / n;
    w.transmission += s.mean_transmission / n;
  }
  return w;
}

TEST(DetectionSamples, WaterConditionsChangeTheStatistics) {
  const WaterStats clear = stats_of(Water::kClear), stained = stats_of(Water::kStained), hazy = stats_of(Water::kHazy);
  // Hazy water attenuates about 5x more than clear water in green/blue (0.7 vs 0.07-0.05 per m) and
  // blurs: the robot's contrast against the veil falls. Measured (seed 5, 40 crops each): grey-level
  // standard deviation clear 34.5, stained 23.7, hazy 19.9; mean transmission 0.80, 0.47, 0.48. The
  // bounds ask for a 1.5x drop in haze and any drop in stained water.
  EXPECT_LT(hazy.contrast * 1.5, clear.contrast) << "clear " << clear.contrast << ", hazy " << hazy.contrast;
  EXPECT_LT(stained.contrast, clear.contrast);
  EXPECT_LT(hazy.transmission, clear.transmission);
  EXPECT_LT(stained.transmission, clear.transmission);
  // Colour cast: clear water is blue (measured mean B - R = 52.5 levels), stained water olive
  // (B - R = -30.5, G - B = 44.7), hazy nearly grey (B - R = 7.5). Bounds at about half the measured.
  EXPECT_GT(clear.blue_minus_red, 25) << clear.blue_minus_red;
  EXPECT_LT(stained.blue_minus_red, -15) << stained.blue_minus_red;
  EXPECT_GT(stained.green_minus_blue, 20) << stained.green_minus_blue;
  EXPECT_LT(std::abs(hazy.blue_minus_red), std::abs(clear.blue_minus_red));
}

TEST(DetectionSamples, BadConfigurationRejected) {
  GeneratorConfig c = crops(1);
  c.waters.clear();
  EXPECT_THROW(DetectionSampleGenerator{c}, Error);
  c = crops(1);
  c.min_distance_m = 2;
  c.max_distance_m = 1;
  EXPECT_THROW(DetectionSampleGenerator{c}, Error);
  EXPECT_THROW(water_from_name("murky"), Error);
  EXPECT_THROW(negative_from_name("shark"), Error);
}

// --- the stage -------------------------------------------------------------------------------------

TEST(DetectionSamplesStage, CropsCarryWholeCropTruthAndEnd) {
  ScratchDir dir;
  auto h = vp_test::make_stage(
      "stage: sim.detection_samples\nparams: {kind: crops, count: 30, seed: 3, size: 40, samples: 1}\n", dir.path());
  int frames = 0;
  while (h.run_frame()) ++frames;
  EXPECT_EQ(frames, 30);
  const auto images = h.outputs_as<Image>("image");
  const auto truth = h.outputs_as<Detections>("truth");
  ASSERT_EQ(images.size(), 30u);
  ASSERT_EQ(truth.size(), 30u);
  int positives = 0;
  const DetectionSampleGenerator reference([] {
    GeneratorConfig c = crops(3, 40);
    c.samples = 1;
    return c;
  }());
  for (size_t k = 0; k < images.size(); ++k) {
    EXPECT_EQ(images[k]->mat.type(), CV_8UC3);
    EXPECT_EQ(images[k]->mat.size(), cv::Size(40, 40));
    EXPECT_EQ(truth[k]->image_size, cv::Size(40, 40));
    const RenderedSample s = reference.render(k);
    EXPECT_TRUE(same_bytes(images[k]->mat, s.image)) << "the stage emits the generator's sample " << k;
    if (s.positive) {
      ++positives;
      ASSERT_EQ(truth[k]->items.size(), 1u);
      EXPECT_EQ(truth[k]->items[0].box, cv::Rect2d(0, 0, 40, 40));
      EXPECT_EQ(truth[k]->items[0].label, 0);
      EXPECT_EQ(truth[k]->items[0].label_name, "robot");
    } else {
      EXPECT_TRUE(truth[k]->items.empty());
    }
  }
  h.close();
  const Metrics m = h.metrics();
  EXPECT_EQ(m.values.at("frames_count"), 30);
  EXPECT_EQ(m.values.at("positives_count"), positives);
  EXPECT_EQ(m.values.at("negatives_count"), 30 - positives);
  EXPECT_EQ(m.values.at("clear_count") + m.values.at("stained_count") + m.values.at("hazy_count"), 30);
}

TEST(DetectionSamplesStage, FramesTruthIsTheRobotBoxes) {
  ScratchDir dir;
  auto h = vp_test::make_stage(
      "stage: sim.detection_samples\n"
      "params: {kind: frames, count: 4, seed: 9, width: 200, height: 150, max_targets: 3, water: [clear]}\n",
      dir.path());
  while (h.run_frame()) {
  }
  const auto truth = h.outputs_as<Detections>("truth");
  ASSERT_EQ(truth.size(), 4u);
  GeneratorConfig c;
  c.frames = true;
  c.width = 200;
  c.height = 150;
  c.seed = 9;
  c.waters = {Water::kClear};
  const DetectionSampleGenerator reference(c);
  size_t boxes = 0;
  for (size_t k = 0; k < truth.size(); ++k) {
    const RenderedSample s = reference.render(k);
    EXPECT_EQ(s.water, Water::kClear);
    std::vector<cv::Rect2d> expected;
    for (const SampleObject& o : s.objects)
      if (o.kind == ObjectKind::kRobot) expected.push_back(cv::Rect2d(o.box));
    ASSERT_EQ(truth[k]->items.size(), expected.size()) << "frame " << k << ": distractors are not in the truth";
    for (size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(truth[k]->items[i].box, expected[i]);
    boxes += expected.size();
  }
  h.close();
  EXPECT_EQ(h.metrics().values.at("targets_count"), static_cast<double>(boxes));
}

TEST(DetectionSamplesStage, BadParametersRejected) {
  ScratchDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"kind: boxes", "kind"},
      {"size: 8", "size"},
      {"count: 0", "count"},
      {"positive_fraction: 1.5", "positive_fraction"},
      {"water: [murky]", "murky"},
      {"water: []", "water"},
      {"negatives: [stone, stone]", "listed twice"},
      {"negatives: [shark]", "shark"},
      {"distance_m: [2, 1]", "distance_m"},
      {"distance_m: [1]", "distance_m"},
      {"samples: 5", "samples"},
      {"max_targets: -1", "max_targets"},
  };
  for (const auto& [params, expected] : cases) {
    // An init-capture: clang 14 (the sanitizer build's compiler) cannot capture a structured binding.
    const std::string message = vp_test::error_of(
        [&, &params = params] { vp_test::make_stage("stage: sim.detection_samples\nparams: {" + params + "}\n", dir.path()); });
    EXPECT_NE(message.find(expected), std::string::npos) << params << ": " << message;
  }
}

}  // namespace
