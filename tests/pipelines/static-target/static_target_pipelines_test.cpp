// pipelines/static-target/: the three localisation methods (and the rectified variant of the
// third) validate against the built stages,
// the two improved methods differ from the traditional one only where they should, and the
// pixel-offset method meets its accuracy goal (<= 2 mm) on the first rendered position.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "../../plugins/stage_test_support.hpp"
#include "visionpipe/core/executor.hpp"
#include "visionpipe/core/validate.hpp"

namespace {

using namespace vp_test;
namespace core = visionpipe::core;

const fs::path kDir = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines/static-target";

const core::Registry& registry() {
  static const core::Registry& r = []() -> const core::Registry& {
    static core::Registry reg;
    reg.load_directory(VISIONPIPE_PLUGIN_DIR);
    return reg;
  }();
  return r;
}

core::ValidatedPipeline validated(const std::string& name, const fs::path& output_dir,
                                  const std::vector<std::string>& overrides = {}) {
  const auto result = core::validate_pipeline(core::load_pipeline(kDir / name, overrides), registry(), {output_dir});
  EXPECT_TRUE(result.ok()) << name << ":\n" << core::format_diagnostics(result.diagnostics);
  return result.pipeline;
}

// node id -> stage name
std::map<std::string, std::string> stages_of(const core::ValidatedPipeline& p) {
  std::map<std::string, std::string> out;
  for (const auto& n : p.nodes) out[n.id] = n.stage->info.name;
  return out;
}

const core::ResolvedNode& node(const core::ValidatedPipeline& p, const std::string& id) {
  for (const auto& n : p.nodes)
    if (n.id == id) return n;
  throw std::runtime_error("no node " + id);
}

std::set<std::string> input_ports(const core::ValidatedPipeline& p, const std::string& id) {
  std::set<std::string> out;
  for (const auto& in : node(p, id).inputs) out.insert(in.port);
  return out;
}

}  // namespace

TEST(StaticTargetPipelines, TheImprovedMethodsChangeOnlyWhatTheyShould) {
  ScratchDir dir;
  const auto traditional = validated("traditional.yaml", dir.path());
  const auto roi = validated("roi.yaml", dir.path());
  const auto offset = validated("pixel-offset.yaml", dir.path());
  ASSERT_FALSE(traditional.nodes.empty());
  ASSERT_FALSE(roi.nodes.empty());
  ASSERT_FALSE(offset.nodes.empty());

  // ROI matching: the same graph plus one ROI node feeding the matcher.
  auto expected_roi = stages_of(traditional);
  expected_roi["roi"] = "detect.roi";
  EXPECT_EQ(stages_of(roi), expected_roi);
  EXPECT_EQ(input_ports(traditional, "match"), (std::set<std::string>{"left", "right"}));
  EXPECT_EQ(input_ports(roi, "match"), (std::set<std::string>{"left", "right", "roi"}));

  // Pixel offset: no matching and no resampling at all (the least squares takes the calibrated
  // cameras' projection matrices); the triangulator takes ROI-local centres and the ROIs. Its
  // rectified variant rectifies first and nothing else.
  const auto rectified = validated("pixel-offset-rectified.yaml", dir.path());
  for (const auto* p : {&offset, &rectified}) {
    const auto stages = stages_of(*p);
    for (const auto& [id, stage] : stages) {
      EXPECT_NE(stage, "stereo.sgbm") << id;
      EXPECT_NE(stage, "stereo.bm") << id;
    }
    EXPECT_EQ(stages.at("triangulate"), "geometry.triangulate_pixel_offset");
    EXPECT_EQ(input_ports(*p, "triangulate"),
              (std::set<std::string>{"left", "right", "left_roi", "right_roi", "geometry"}));
  }
  EXPECT_EQ(stages_of(offset).count("rectify"), 0u);
  EXPECT_EQ(std::get<std::string>(node(offset, "triangulate").params.at("projection")), "original");
  auto expected_rectified = stages_of(offset);
  expected_rectified.erase("calibration");
  expected_rectified["rectify"] = "stereo.rectify";
  EXPECT_EQ(stages_of(rectified), expected_rectified);
  EXPECT_EQ(std::get<std::string>(node(rectified, "triangulate").params.at("projection")), "rectified");
  // The source is the one node a user swaps for real cameras: the same in all of them.
  for (const auto* p : {&traditional, &roi, &offset, &rectified}) EXPECT_EQ(stages_of(*p).at("scene"), "sim.scene");
}

TEST(StaticTargetPipelines, PixelOffsetMeetsItsAccuracyGoalOnTheFirstPosition) {
  ScratchDir dir;
  const auto p = validated("pixel-offset.yaml", dir.path());
  ASSERT_FALSE(p.nodes.empty());
  core::RunOptions options;
  options.output_dir = dir.path();
  options.max_frames = 1;  // rendering a 2448 x 2048 pair takes seconds
  options.threads = 2;
  const auto result = core::run_pipeline(p, registry(), options);
  ASSERT_TRUE(result.ok) << (result.failure ? result.failure->str() : "");
  const auto& evaluation = result.metrics.at("evaluate");
  ASSERT_EQ(evaluation.at("matched_count"), 1.0);
  EXPECT_LE(evaluation.at("mean_error_mm"), 2.0);
  EXPECT_TRUE(fs::exists(dir / "positions.csv"));
  EXPECT_TRUE(fs::exists(dir / "errors.csv"));
}

// --- the error budget (budget/*.yaml) --------------------------------------------------------------

namespace {

// evaluate's metrics after the first position, with `overrides`.
std::map<std::string, double> first_position(const std::string& name, const std::vector<std::string>& overrides) {
  ScratchDir dir;
  const auto p = validated(name, dir.path(), overrides);
  if (p.nodes.empty()) return {};
  core::RunOptions options;
  options.output_dir = dir.path();
  options.max_frames = 1;
  options.threads = 2;
  const auto result = core::run_pipeline(p, registry(), options);
  EXPECT_TRUE(result.ok) << name << ": " << (result.failure ? result.failure->str() : "");
  return result.ok ? result.metrics.at("evaluate") : std::map<std::string, double>{};
}

}  // namespace

// The budget pipelines are the methods with their error stages neutral: the same errors as the
// methods at the ball's first position (ROI: the 0.82 R surface bias, ~16.4 mm; pixel-offset below
// 0.2 mm); a calibration rotation of 0.1 deg about y (the right camera turned: 1.75 mrad, about
// f * 1.75e-3 = 6.1 px of the 497 px disparity at 0.7 m, so Z * 6.1 / 497 = 8.5 mm; measured 8.7 mm)
// costs pixel-offset that much in depth; read noise of 8 DN (of 255) moves its circle centres by a
// fraction of a pixel (measured 0.04 mm), well under 1 mm.
TEST(StaticTargetBudget, NeutralErrorStagesChangeNothingAndEachErrorCostsWhatItShould) {
  const auto roi = first_position("budget/roi.yaml", {});
  ASSERT_FALSE(roi.empty());
  EXPECT_NEAR(roi.at("mean_error_mm"), first_position("roi.yaml", {}).at("mean_error_mm"), 0.5);
  const auto offset = first_position("budget/pixel-offset.yaml", {});
  ASSERT_EQ(offset.at("matched_count"), 1.0);
  EXPECT_LT(offset.at("mean_error_mm"), 0.2);

  const auto rotated = first_position(
      "budget/pixel-offset.yaml", {"calibration_error.rotation_error_deg=0.1", "calibration_error.rotation_axis=y"});
  ASSERT_EQ(rotated.at("matched_count"), 1.0);
  EXPECT_GT(rotated.at("mean_error_mm"), 6.0);
  EXPECT_LT(rotated.at("mean_error_mm"), 12.0);
  EXPECT_GT(std::abs(rotated.at("mean_error_z_mm")), 0.8 * rotated.at("mean_error_mm")) << "mostly depth";

  const auto noisy = first_position("budget/pixel-offset.yaml",
                                    {"imaging/noise_left.sigma_dn=8", "imaging/noise_right.sigma_dn=8"});
  ASSERT_EQ(noisy.at("matched_count"), 1.0);
  EXPECT_LT(noisy.at("mean_error_mm"), 1.0);
  EXPECT_NE(noisy.at("mean_error_mm"), offset.at("mean_error_mm"));
}
