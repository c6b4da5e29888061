// The pipelines of pipelines/demo/: they validate against the installed stages, and they run
// through the real executor to the files they promise. The inputs come from Debian's opencv-doc
// package; the run tests skip, visibly, when it is not installed.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../../plugins/stage_test_support.hpp"
#include "visionpipe/core/executor.hpp"
#include "visionpipe/core/validate.hpp"

namespace {

using namespace vp_test;
namespace core = visionpipe::core;

const fs::path kDemoDir = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines/demo";
const fs::path kOpenCvData = "/usr/share/doc/opencv-doc/examples/data";

// Loaded once for the whole test program.
const core::Registry& registry() {
  static const core::Registry& r = [] () -> const core::Registry& {
    static core::Registry reg;
    reg.load_directory(VISIONPIPE_PLUGIN_DIR);
    return reg;
  }();
  return r;
}

core::ValidatedPipeline validated(const std::string& name, const fs::path& output_dir) {
  const auto result = core::validate_pipeline(core::load_pipeline(kDemoDir / name), registry(), {output_dir});
  EXPECT_TRUE(result.ok()) << name << ":\n" << core::format_diagnostics(result.diagnostics);
  return result.pipeline;
}

core::RunResult run(const core::ValidatedPipeline& p, const fs::path& output_dir,
                    std::optional<std::uint64_t> max_frames = std::nullopt) {
  core::RunOptions options;
  options.output_dir = output_dir;
  options.max_frames = max_frames;
  options.threads = 2;
  auto result = core::run_pipeline(p, registry(), options);
  EXPECT_TRUE(result.ok) << (result.failure ? result.failure->str() : "no failure recorded");
  return result;
}

TEST(DemoPipelines, AllValidate) {
  ScratchDir dir;
  for (const char* name : {"video-edges.yaml", "image-sequence.yaml", "image-sequence-small.yaml"}) {
    SCOPED_TRACE(name);
    EXPECT_FALSE(validated(name, dir.path()).nodes.empty());
  }
}

TEST(DemoPipelines, SmallVariantOnlyChangesTheScale) {
  ScratchDir dir;
  const auto base = validated("image-sequence.yaml", dir.path());
  const auto small = validated("image-sequence-small.yaml", dir.path());
  ASSERT_EQ(base.nodes.size(), small.nodes.size());
  for (size_t i = 0; i < base.nodes.size(); ++i) {
    SCOPED_TRACE(base.nodes[i].id);
    EXPECT_EQ(base.nodes[i].id, small.nodes[i].id);
    for (const auto& [key, value] : base.nodes[i].params.all()) {
      const auto& other = small.nodes[i].params.at(key);
      if (base.nodes[i].id == "resize" && key == "scale") {
        EXPECT_EQ(std::get<double>(value), 0.5);
        EXPECT_EQ(std::get<double>(other), 0.25);
      } else {
        EXPECT_EQ(value, other) << key;
      }
    }
  }
}

TEST(DemoPipelines, VideoEdgesWritesEdgeMapsAndTheMetricsTable) {
  if (!fs::exists(kOpenCvData / "Megamind.avi")) GTEST_SKIP() << "opencv-doc is not installed";
  ScratchDir dir;
  const auto result = run(validated("video-edges.yaml", dir.path()), dir.path(), 60);
  EXPECT_EQ(result.frames, 60u);
  // every: 50 -> frames 0 and 50.
  EXPECT_EQ(entries(dir / "edges"), (std::vector<std::string>{"edges_000000.png", "edges_000050.png"}));
  const cv::Mat edges = cv::imread((dir / "edges/edges_000050.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(edges.type(), CV_8UC1);
  EXPECT_EQ(edges.size(), cv::Size(720, 528));
  EXPECT_GT(cv::countNonZero(edges), 1000);  // a real scene has edges

  const std::string csv = read_text(dir / "frame_metrics.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "frame_index,timestamp_ns,max_intensity_dn,mean_intensity_dn,min_intensity_dn,stddev_intensity_dn");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 61);  // header + one row per frame
  EXPECT_EQ(result.metrics.at("frame_metrics").at("rows_count"), 60);
  EXPECT_EQ(result.metrics.at("save_edges").at("images_written_count"), 2);
}

TEST(DemoPipelines, ImageSequenceSmallWritesEveryImageAtAQuarterSize) {
  if (!fs::exists(kOpenCvData / "left01.jpg")) GTEST_SKIP() << "opencv-doc is not installed";
  ScratchDir dir;
  const auto result = run(validated("image-sequence-small.yaml", dir.path()), dir.path());
  EXPECT_EQ(result.frames, 13u);  // left01..left09, left11..left14
  const auto names = entries(dir / "edges");
  ASSERT_EQ(names.size(), 13u);
  EXPECT_EQ(names.front(), "left_000000.png");
  EXPECT_EQ(cv::imread((dir / "edges" / names.front()).string(), cv::IMREAD_UNCHANGED).size(), cv::Size(160, 120));

  const auto table = nlohmann::json::parse(read_text(dir / "frame_metrics.json"));
  ASSERT_EQ(table.size(), 13u);
  EXPECT_EQ(table[12]["frame_index"], 12);
  EXPECT_EQ(table[12]["timestamp_ns"], 12'000'000'000LL);  // fps: 1
  EXPECT_GT(table[0]["mean_intensity_dn"].get<double>(), 0);
}

}  // namespace
