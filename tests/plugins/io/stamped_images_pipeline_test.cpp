// io.stamped_images in a pipeline, through the visionpipe CLI: the EuRoC micro recording's cam0
// (timestamps from its data.csv) and cam1 (timestamps from its file names) as two timed sources
// feeding stereo.rectify's two exact inputs, calibrated from the recording's sensor.yaml files.
// In step, every pair is rectified and nothing is unmatched; with some of cam1's stamps shifted
// (a list the test writes) the executor pairs only what shares a timestamp and counts the rest.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "../../core/cli/process.hpp"
#include "../stage_test_support.hpp"
#include "../stereo/stereo_test_data.hpp"

namespace {

using namespace vp_test;
using visionpipe::cli_test::ProcessResult;
using visionpipe::cli_test::run_process;

// Two stamped cameras into stereo.rectify; `cam1_params` says where cam1's timestamps come from.
std::string stereo_pipeline(const fs::path& mav0, const std::string& cam1_params) {
  return "name: stamped-stereo\n"
         "nodes:\n"
         "  - id: cam0\n"
         "    stage: io.stamped_images\n"
         "    params: {folder: \"" + (mav0 / "cam0/data").string() + "\", csv: \"" + (mav0 / "cam0/data.csv").string() +
         "\", color: gray, camera: cam0}\n"
         "  - id: cam1\n"
         "    stage: io.stamped_images\n"
         "    params: {folder: \"" + (mav0 / "cam1/data").string() + "\", " + cam1_params + ", color: gray, camera: cam1}\n"
         "  - id: rectify\n"
         "    stage: stereo.rectify\n"
         "    params: {calibration: \"" + mav0.string() + "\"}\n"
         "    inputs: {left: cam0.image, right: cam1.image}\n";
}

ProcessResult run_pipeline(const fs::path& pipeline, const fs::path& output) {
  return run_process(VISIONPIPE_CLI, {"run", pipeline.string(), "--output", output.string()}, std::chrono::seconds(120));
}

nlohmann::json metrics_of(const fs::path& output) {
  std::ifstream in(output / "metrics.json");
  return nlohmann::json::parse(in);
}

TEST(StampedImagesPipeline, TwoStampedCamerasFeedARectifierInStep) {
  VP_REQUIRE_EUROC_MICRO();
  const fs::path mav0 = vp_stereo_test::euroc_micro_dir() / "mav0";
  ScratchDir dir;
  write_text(dir / "stereo.yaml", stereo_pipeline(mav0, "timestamps: from_names"));
  const ProcessResult r = run_pipeline(dir / "stereo.yaml", dir / "out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = metrics_of(dir / "out");
  EXPECT_EQ(m.at("cam0").at("frames_count").get<double>(), 95);
  EXPECT_EQ(m.at("cam1").at("frames_count").get<double>(), 95);
  EXPECT_EQ(m.at("rectify").at("frames_count").get<double>(), 95);
  EXPECT_NEAR(m.at("rectify").at("baseline_m").get<double>(), 0.1101, 0.0005);
  EXPECT_FALSE(m.at("rectify").contains("left_unmatched_count")) << m.dump();
  EXPECT_FALSE(m.at("rectify").contains("right_unmatched_count")) << m.dump();
  EXPECT_EQ(r.err.find("no partner"), std::string::npos) << r.err;
}

TEST(StampedImagesPipeline, ShiftedStampsAreCountedUnmatched) {
  VP_REQUIRE_EUROC_MICRO();
  const fs::path mav0 = vp_stereo_test::euroc_micro_dir() / "mav0";
  ScratchDir dir;
  // cam1's first 95 rows, with frames 40..49 stamped 1 ms late: those ten pairs share no timestamp.
  std::ifstream in(mav0 / "cam1/data.csv");
  std::string line, shifted;
  int row = 0;
  while (std::getline(in, line) && row < 95) {
    if (line.empty() || line[0] == '#') continue;
    const size_t comma = line.find(',');
    std::int64_t t = std::stoll(line.substr(0, comma));
    if (row >= 40 && row < 50) t += 1'000'000;
    shifted += std::to_string(t) + line.substr(comma) + "\n";
    ++row;
  }
  ASSERT_EQ(row, 95);
  write_text(dir / "cam1-shifted.csv", shifted);
  write_text(dir / "stereo.yaml", stereo_pipeline(mav0, "csv: \"" + (dir / "cam1-shifted.csv").string() + "\""));
  const ProcessResult r = run_pipeline(dir / "stereo.yaml", dir / "out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = metrics_of(dir / "out");
  EXPECT_EQ(m.at("cam0").at("frames_count").get<double>(), 95);
  EXPECT_EQ(m.at("cam1").at("frames_count").get<double>(), 95);
  EXPECT_EQ(m.at("rectify").at("frames_count").get<double>(), 85);
  EXPECT_EQ(m.at("rectify").at("left_unmatched_count").get<double>(), 10) << m.dump();
  EXPECT_EQ(m.at("rectify").at("right_unmatched_count").get<double>(), 10) << m.dump();
  for (const char* input : {"left", "right"})
    EXPECT_NE(r.err.find("visionpipe: warning: node 'rectify': input '" + std::string(input) +
                         "' (exact): 10 packets found no partner on the other exact inputs"),
              std::string::npos)
        << r.err;
}

}  // namespace
