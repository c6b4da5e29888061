// pipelines/sim/detection_*.yaml through the visionpipe CLI, read back with io.labelled_images: the
// files on disk are the generator's samples, byte for byte, with their truth.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "../stage_test_support.hpp"
#include "detection_samples.hpp"

namespace {

namespace fs = std::filesystem;
using namespace visionpipe;
using namespace visionpipe::sim::detection;
using vp_test::ScratchDir;

struct CliRun {
  int exit_code = -1;
  std::string output;
};

CliRun cli(const std::string& args, const ScratchDir& dir) {
  const fs::path log = dir / "cli.log";
  const std::string command = std::string(VISIONPIPE_CLI) + " " + args + " --plugin-path " + VISIONPIPE_PLUGIN_DIR +
                              " > " + log.string() + " 2>&1 < /dev/null";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, vp_test::read_text(log)};
}

std::string pipeline(const std::string& name) {
  return std::string(VISIONPIPE_SOURCE_DIR) + "/pipelines/sim/" + name + ".yaml";
}

TEST(DetectionPipelines, AllValidate) {
  ScratchDir dir;
  for (const char* name : {"detection_crops_dataset", "detection_crops_testset", "detection_frames_dataset"}) {
    const CliRun r = cli("validate " + pipeline(name), dir);
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.output;
  }
}

TEST(DetectionPipelines, CropTestSetRoundTrips) {
  ScratchDir dir;
  const CliRun r = cli("run " + pipeline("detection_crops_testset") + " --set samples.count=40 --output " + dir.str(), dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto h = vp_test::make_stage("stage: io.labelled_images\nparams: {list: detection-crops-test/list.txt}\n", dir.path());
  while (h.run_frame()) {
  }
  const auto truth = h.outputs_as<Detections>("truth");
  ASSERT_EQ(truth.size(), 40u);
  int positives_read = 0;
  for (const auto& t : truth) positives_read += !t->items.empty();
  GeneratorConfig c;
  c.seed = 2;  // the test set's seed
  const DetectionSampleGenerator g(c);
  int positives = 0;
  for (std::uint64_t k = 0; k < 40; ++k) positives += g.render(k).positive;
  EXPECT_EQ(positives_read, positives);
  EXPECT_EQ(positives, 20) << "positive_fraction 0.5 is exact over two blocks of 20";
}

TEST(DetectionPipelines, FramesRoundTripBytesAndBoxes) {
  ScratchDir dir;
  const CliRun r = cli("run " + pipeline("detection_frames_dataset") +
                           " --set samples.count=5 --set samples.width=160 --set samples.height=120 --output " + dir.str(),
                       dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto h = vp_test::make_stage("stage: io.labelled_images\nparams: {frames: detection-frames}\n", dir.path());
  while (h.run_frame()) {
  }
  const auto images = h.outputs_as<Image>("image");
  const auto truth = h.outputs_as<Detections>("truth");
  ASSERT_EQ(images.size(), 5u);
  GeneratorConfig c;
  c.frames = true;
  c.width = 160;
  c.height = 120;
  c.seed = 1;
  const DetectionSampleGenerator g(c);
  size_t boxes = 0;
  for (std::uint64_t k = 0; k < 5; ++k) {
    const RenderedSample s = g.render(k);
    EXPECT_EQ(cv::norm(images[k]->mat, s.image, cv::NORM_INF), 0) << "frame " << k << " (PNG is lossless)";
    std::vector<cv::Rect> expected;
    for (const SampleObject& o : s.objects)
      if (o.kind == ObjectKind::kRobot) expected.push_back(o.box);
    ASSERT_EQ(truth[k]->items.size(), expected.size()) << "frame " << k;
    for (size_t i = 0; i < expected.size(); ++i) {
      // YOLO labels keep 10 significant digits of normalised coordinates: 1e-6 px here.
      const cv::Rect2d& b = truth[k]->items[i].box;
      EXPECT_NEAR(b.x, expected[i].x, 1e-6);
      EXPECT_NEAR(b.y, expected[i].y, 1e-6);
      EXPECT_NEAR(b.width, expected[i].width, 1e-6);
      EXPECT_NEAR(b.height, expected[i].height, 1e-6);
      EXPECT_EQ(truth[k]->items[i].label, 0);
    }
    boxes += expected.size();
  }
  EXPECT_GT(boxes, 0u) << "5 frames with 0..3 robots";
}

}  // namespace
