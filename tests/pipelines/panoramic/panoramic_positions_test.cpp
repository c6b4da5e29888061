// pipelines/panoramic/positions.yaml through the visionpipe CLI: the panoramic paper's binocular
// experiment, 20 random positions 1.5 m in front of each pair. Measured rmse_distance_m (Eq. 9):
// 0.0107, 0.0101, 0.0111, 0.0127 m for pairs I-IV (the paper: 0.145-0.194 m; the goal:
// 0.05 m). Bounds: every pair scores its 20 positions and no other, RMSE under 0.02 m, the signed
// range bias within 10 mm (measured -5.5 to +1.9 mm).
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

// pipelines/panoramic/trajectory.yaml: the target circling twice at 1.5 m. Measured RMSE: each pair
// 23.6-24.1 mm (26 frames each), fused 20.3 mm (80 frames), tracked 14.6 mm (79 frames, one track),
// mean NEES 2.2-3.3. Bounds: each pair under 30 mm, fused under each pair's best, tracked under
// fused; one track for one target; NEES 1-6 (the covariance neither far too small nor too large).
TEST(PanoramicTrajectory, FusedAndTrackedBeatEveryPair) {
  ScratchDir dir;
  const ProcessResult r = run_process(
      VISIONPIPE_CLI,
      {"run", (fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines" / "panoramic" / "trajectory.yaml").string(), "--output",
       (dir / "out").string()},
      std::chrono::seconds(600));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = nlohmann::json::parse(read_text(dir / "out" / "metrics.json"));
  double best_pair = 1e9;
  for (int pair = 0; pair < 4; ++pair) {
    const auto& e = m.at("pair" + std::to_string(pair) + "/evaluate");
    EXPECT_GE(e.at("matched_count").get<double>(), 20) << pair;
    EXPECT_LT(e.at("rmse_mm").get<double>(), 30.0) << pair;
    best_pair = std::min(best_pair, e.at("rmse_mm").get<double>());
  }
  const auto& fused = m.at("fused_error");
  const auto& tracked = m.at("track_error");
  EXPECT_EQ(fused.at("matched_count").get<double>(), 80);
  EXPECT_GE(tracked.at("matched_count").get<double>(), 79);
  EXPECT_EQ(tracked.at("extra_count").get<double>(), 0) << "one track";
  EXPECT_LT(fused.at("rmse_mm").get<double>(), best_pair);
  EXPECT_LT(tracked.at("rmse_mm").get<double>(), fused.at("rmse_mm").get<double>());
  EXPECT_EQ(m.at("fuse").at("tracks_started_count").get<double>(), 1);
  EXPECT_GT(m.at("fuse").at("merged_count").get<double>(), 10) << "overlapping pairs fused";
  for (const char* node : {"fused_error", "track_error"}) {
    EXPECT_GT(m.at(node).at("mean_nees").get<double>(), 1.0) << node;
    EXPECT_LT(m.at(node).at("mean_nees").get<double>(), 6.0) << node;
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "top_view.png"));
}
