// pipelines/panoramic/positions-fisheye.yaml through the visionpipe CLI: the panoramic paper's
// binocular experiment with 130 deg equidistant fisheye lenses (share/rigs/panoramic_fisheye.yaml),
// rectified through cv::fisheye to 200 px. Measured on the whole run (80 frames, 20 positions per
// pair): rmse_distance_m 0.0123 / 0.0103 / 0.0091 / 0.0138 m for pairs I-IV (the pinhole rig's
// positions.yaml: 0.0107-0.0127; the goal 0.05 m). The test runs frames 0-19, pair I's 20
// positions (measured there: 0.0123 m, signed range bias -4.3 mm, max 3-D error 31.1 mm), for the
// suite's time. Bounds as for the pinhole rig: pair I scores its 20 positions and nothing else, RMSE
// under 0.02 m (the goal's 0.05 with the pinhole test's margin), |bias| under 10 mm; the other
// pairs see no target in these frames and score nothing; every box reaches the rectified view.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "../../core/cli/process.hpp"
#include "../../plugins/stage_test_support.hpp"

using namespace vp_test;
using visionpipe::cli_test::ProcessResult;
using visionpipe::cli_test::run_process;

TEST(PanoramicPositionsFisheye, PairOneWithinTwoCentimetresOfRangeThroughFisheyeRectification) {
  ScratchDir dir;
  const ProcessResult r = run_process(
      VISIONPIPE_CLI,
      {"run", (fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "positions-fisheye.yaml").string(),
       "--output", (dir / "out").string(), "--frames", "20"},
      std::chrono::seconds(600));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto metrics = nlohmann::json::parse(read_text(dir / "out" / "metrics.json"));
  const auto& rectify = metrics.at("pair0/rectify");
  EXPECT_EQ(rectify.at("focal_px").get<double>(), 200) << "the 130 deg field kept across 858 px";
  EXPECT_EQ(rectify.at("passed_through_count").get<double>(), 0) << "fisheye views are always resampled";
  const auto& boxes = metrics.at("pair0/boxes");
  EXPECT_EQ(boxes.at("boxes_count").get<double>(), 20);
  EXPECT_EQ(boxes.at("dropped_count").get<double>(), 0);
  const auto& m = metrics.at("pair0/evaluate");
  EXPECT_EQ(m.at("matched_count").get<double>(), 20) << "its own 20 positions";
  EXPECT_EQ(m.at("extra_count").get<double>(), 0);
  ASSERT_TRUE(m.at("rmse_distance_m").is_number());
  EXPECT_LT(m.at("rmse_distance_m").get<double>(), 0.02);
  EXPECT_LT(std::abs(m.at("mean_distance_error_mm").get<double>()), 10.0);
  for (int pair = 1; pair < 4; ++pair) {
    const auto& other = metrics.at("pair" + std::to_string(pair) + "/evaluate");
    EXPECT_EQ(other.at("matched_count").get<double>(), 0) << pair;
    EXPECT_EQ(other.at("extra_count").get<double>(), 0) << pair;
  }
}
