// pipelines/panoramic/positions.yaml through the visionpipe CLI: the panoramic paper's binocular
// experiment, 20 random positions 1.5 m in front of each pair. Measured rmse_distance_m (Eq. 9):
// 0.0100, 0.0102, 0.0112, 0.0130 m for pairs I-IV (the paper: 0.145-0.194 m; the goal:
// 0.05 m). Bounds: every pair scores its 20 positions and no other, RMSE under 0.02 m, the signed
// range bias within 10 mm (measured -3.3 to +3.7 mm).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../../core/cli/process.hpp"
#include "../../plugins/stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::cli_test::ProcessResult;
using visionpipe::cli_test::run_process;

}  // namespace

TEST(PanoramicPositions, EveryPairWithinTwoCentimetresOfRange) {
  ScratchDir dir;
  const ProcessResult r = run_process(
      VISIONPIPE_CLI,
      {"run", (fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "positions.yaml").string(), "--output",
       (dir / "out").string()},
      std::chrono::seconds(600));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto metrics = nlohmann::json::parse(read_text(dir / "out" / "metrics.json"));
  for (int pair = 0; pair < 4; ++pair) {
    const auto& m = metrics.at("pair" + std::to_string(pair) + "/evaluate");
    SCOPED_TRACE(pair);
    EXPECT_EQ(m.at("matched_count").get<double>(), 20) << "its own 20 positions";
    EXPECT_EQ(m.at("extra_count").get<double>(), 0);
    ASSERT_TRUE(m.at("rmse_distance_m").is_number());
    EXPECT_LT(m.at("rmse_distance_m").get<double>(), 0.02);
    EXPECT_LT(std::abs(m.at("mean_distance_error_mm").get<double>()), 10.0);
  }
}
