// pipelines/service-robot/: every pipeline validates against the built stages, and the coarse
// localization from the ceiling camera (coarse.yaml) meets the issue's +-2 cm on the synthetic
// scenario wherever the head mark is seen whole, and so does its fusion with the odometry; the head
// transform (head-transform.yaml) puts what the head camera sees where the robot has it; the plate's
// angle (plate-detect.yaml) is within the 1 deg; the head stereo (precise.yaml) meets +-5 mm
// at the table; hierarchical.yaml hands over from one to the other.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

#include "../../plugins/stage_test_support.hpp"
#include "visionpipe/core/executor.hpp"
#include "visionpipe/core/validate.hpp"

namespace {

using namespace vp_test;
namespace core = visionpipe::core;

const fs::path kDir = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines/service-robot";

const core::Registry& registry() {
  static const core::Registry& r = []() -> const core::Registry& {
    static core::Registry reg;
    reg.load_directory(VISIONPIPE_PLUGIN_DIR);
    return reg;
  }();
  return r;
}

}  // namespace

TEST(ServiceRobotPipelines, EveryPipelineValidatesWithoutWarnings) {
  ScratchDir dir;
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(kDir)) {
    if (entry.path().extension() != ".yaml") continue;
    // A subgraph file (head_precise.yaml) is validated through the pipelines that use it.
    if (read_text(entry.path()).find("\nsubgraph:") != std::string::npos) continue;
    SCOPED_TRACE(entry.path().filename().string());
    const auto v = core::validate_pipeline(core::load_pipeline(entry.path()), registry(), {dir.path()});
    EXPECT_TRUE(v.ok()) << core::format_diagnostics(v.diagnostics);
    for (const auto& d : v.diagnostics) EXPECT_NE(d.severity, core::Severity::kWarning) << core::format_diagnostic(d);
    ++checked;
  }
  EXPECT_GE(checked, 6);
}

TEST(ServiceRobotPipelines, CoarseLocalizationIsWithinTwoCentimetres) {
  ScratchDir dir;
  const auto v = core::validate_pipeline(core::load_pipeline(kDir / "coarse.yaml"), registry(), {dir.path()});
  ASSERT_TRUE(v.ok()) << core::format_diagnostics(v.diagnostics);
  core::RunOptions options;
  options.output_dir = dir.path();
  options.threads = 2;
  const auto result = core::run_pipeline(v.pipeline, registry(), options);
  ASSERT_TRUE(result.ok) << (result.failure ? result.failure->str() : "");
  const auto& error = result.metrics.at("fix_error");
  const auto& fused = result.metrics.at("coarse_error");
  const auto& fuse = result.metrics.at("fuse");
  const auto& locate = result.metrics.at("locate");
  std::cout << "[ figures  ] coarse: " << error.at("matched_count") << " of 50 frames located, mean error "
            << error.at("mean_error_mm") << " mm (x " << error.at("mean_abs_error_x_mm") << ", y "
            << error.at("mean_abs_error_y_mm") << ", z " << error.at("mean_abs_error_z_mm") << "), max "
            << error.at("max_error_mm") << " mm; " << locate.at("cut_by_border_count") << " marks cut by the border\n";
  // The mark is in the ceiling view in 38 of the 50 frames; 3 of those, entering the view, are
  // cut by the image border and dropped (measured: 35 located).
  EXPECT_GE(error.at("matched_count"), 33);
  EXPECT_EQ(error.at("extra_count"), 0);
  EXPECT_LT(error.at("mean_error_mm"), 20.0);
  EXPECT_LT(error.at("max_error_mm"), 20.0);
  // Horizontally the error is a few millimetres (measured max 4.6 mm); z is the 5 mm between the
  // face the camera sees and the mark's centre, which the truth gives.
  EXPECT_LT(std::hypot(error.at("max_abs_error_x_mm"), error.at("max_abs_error_y_mm")), 10.0);
  EXPECT_NEAR(error.at("mean_error_z_mm"), 5.0, 0.01);
  // The fused position at the images' timestamps: from the first fix on, every frame, as accurate.
  std::cout << "[ figures  ] fused: " << fused.at("matched_count") << " frames, mean " << fused.at("mean_error_mm")
            << " mm, max " << fused.at("max_error_mm") << " mm; heading offset " << fuse.at("heading_offset_deg")
            << " deg; " << fuse.at("positions_count") << " positions at 50 Hz\n";
  EXPECT_EQ(fused.at("matched_count"), 50 - 15) << "every frame from the first fix (frame 15) on";
  EXPECT_LT(fused.at("max_error_mm"), 20.0);
  EXPECT_NEAR(fuse.at("heading_offset_deg"), 30.0, 1.0) << "the robot starts at yaw 30 deg, its odometry at 0";
  EXPECT_GT(fuse.at("positions_count"), 4 * fused.at("matched_count")) << "positions between the ceiling frames too";
}

namespace {

// Runs a pipeline file; its metrics by node.
std::map<std::string, std::map<std::string, double>> run_metrics(const fs::path& file, const fs::path& output) {
  const auto v = core::validate_pipeline(core::load_pipeline(file), registry(), {output});
  EXPECT_TRUE(v.ok()) << core::format_diagnostics(v.diagnostics);
  if (!v.ok()) return {};
  core::RunOptions options;
  options.output_dir = output;
  options.threads = 2;
  const auto result = core::run_pipeline(v.pipeline, registry(), options);
  EXPECT_TRUE(result.ok) << (result.failure ? result.failure->str() : "");
  return result.metrics;
}

}  // namespace

// head-transform.yaml: the encoders' 20 Hz stream, through geometry.head_transform and the frame
// tree, puts the plate (seen from the head camera) where the renderer has it on the robot. Without
// encoder noise the error is nil, so the paper's 6 cm offset, the tilt's sign and the head's mount
// agree with how the scene mounts the cameras; the 0.05 deg noise costs millimetres; the offset's
// sign flipped costs its 12 cm.
TEST(ServiceRobotPipelines, HeadTransformPutsThePlateWhereTheRobotHasIt) {
  ScratchDir dir;
  const auto shipped = run_metrics(kDir / "head-transform.yaml", dir / "shipped");
  ASSERT_FALSE(shipped.empty());
  const auto& error = shipped.at("head_error");
  std::cout << "[ figures  ] head transform, 0.05 deg encoder noise: " << error.at("matched_count")
            << " target positions (50 frames x 6), mean " << error.at("mean_error_mm") << " mm, max " << error.at("max_error_mm") << " mm; "
            << shipped.at("head").at("transforms_count") << " encoder samples\n";
  EXPECT_EQ(error.at("matched_count"), 50 * 6);
  EXPECT_EQ(error.at("extra_count"), 0);
  EXPECT_GT(shipped.at("head").at("transforms_count"), 90) << "the encoders run at 20 Hz beside 10 Hz images";
  EXPECT_LT(error.at("max_error_mm"), 10.0);
  EXPECT_GT(error.at("max_error_mm"), 0.1) << "the encoder noise shows";

  const auto variant = [&](const std::string& name, const std::string& nodes) {
    const fs::path file = dir / (name + ".yaml");
    write_text(file, "extends: " + (kDir / "head-transform.yaml").string() + "\nnodes:\n" + nodes);
    return run_metrics(file, dir / name);
  };
  const auto exact = variant("exact", "  - {id: pan_encoder, params: {noise_sigma: 0}}\n"
                                      "  - {id: tilt_encoder, params: {noise_sigma: 0}}\n");
  ASSERT_FALSE(exact.empty());
  std::cout << "[ figures  ] head transform, exact encoders: max " << exact.at("head_error").at("max_error_mm")
            << " mm\n";
  EXPECT_EQ(exact.at("head_error").at("matched_count"), 50 * 6);
  EXPECT_LT(exact.at("head_error").at("max_error_mm"), 0.01);

  const auto flipped = variant("flipped", "  - {id: pan_encoder, params: {noise_sigma: 0}}\n"
                                          "  - {id: tilt_encoder, params: {noise_sigma: 0}}\n"
                                          "  - {id: head, params: {offset_m: [0.06, 0, 0]}}\n");
  ASSERT_FALSE(flipped.empty());
  EXPECT_NEAR(flipped.at("head_error").at("mean_error_mm"), 120.0, 0.01);
}

// precise.yaml: the head stereo chain (colour mark, NCC with the left-right check in its region,
// trimmed mean disparity, head transform) on every frame of the approach. The mark is seen in 48 of
// 50 frames (measured); near the table (the last 24 frames, plate 1.0-1.3 m from the cameras) the
// error stays under the 5 mm (measured max 3.6 mm), farther out (2.4 m at the start, where
// one pixel of disparity is 10 cm of depth) under 1.5 cm (measured max 11.4 mm, mean 3.1 mm).
TEST(ServiceRobotPipelines, PreciseLocalizationIsWithinFiveMillimetresAtTheTable) {
  ScratchDir dir;
  const auto m = run_metrics(kDir / "precise.yaml", dir.path());
  ASSERT_FALSE(m.empty());
  const auto& error = m.at("precise_error");
  std::cout << "[ figures  ] precise: " << error.at("matched_count") << " of 50 frames, mean " << error.at("mean_error_mm")
            << " mm (x " << error.at("mean_abs_error_x_mm") << ", y " << error.at("mean_abs_error_y_mm") << ", z "
            << error.at("mean_abs_error_z_mm") << "), max " << error.at("max_error_mm") << " mm\n";
  EXPECT_GE(error.at("matched_count"), 46);
  EXPECT_EQ(error.at("extra_count"), 0);
  EXPECT_LT(error.at("mean_error_mm"), 5.0);
  EXPECT_LT(error.at("max_error_mm"), 15.0);
  double near_max = 0;
  int near_frames = 0;
  for (int frame = 26; frame < 50; ++frame) {
    const auto it = error.find("frame" + std::to_string(frame) + "_error_mm");
    if (it == error.end()) continue;
    near_max = std::max(near_max, it->second);
    ++near_frames;
  }
  std::cout << "[ figures  ] precise at the table (frames 26-49): " << near_frames << " frames, max " << near_max << " mm\n";
  EXPECT_GE(near_frames, 22);
  EXPECT_LT(near_max, 5.0);
  // The plate's angle on every frame it is found (47 of 50, measured): mean 0.95 deg, the worst
  // frames far from the table (max 6.7 deg at 2.4 m, where the plate is 60 px wide).
  const auto& angle = m.at("angle_error");
  std::cout << "[ figures  ] precise angle: " << angle.at("matched_count") << " frames, mean " << angle.at("mean_error_deg")
            << " deg, max " << angle.at("max_error_deg") << " deg\n";
  EXPECT_GE(angle.at("matched_count"), 45);
  EXPECT_LT(angle.at("mean_error_deg"), 2.0);
}

// hierarchical.yaml: the hand-over by the runtime profiles. The robot is 1.56 m from the goal at
// the start; the fused coarse position crosses 0.5 m once (measured at 2.72 s), the profile opens the
// head gates, and the precise chain runs only from then on (22 of 50 images, measured), within 5 mm.
TEST(ServiceRobotPipelines, HierarchicalHandsOverFromCoarseToPreciseOnce) {
  ScratchDir dir;
  const auto v = core::validate_pipeline(core::load_pipeline(kDir / "hierarchical.yaml"), registry(), {dir.path()});
  ASSERT_TRUE(v.ok()) << core::format_diagnostics(v.diagnostics);
  core::RunOptions options;
  options.output_dir = dir.path();
  options.threads = 2;
  const auto result = core::run_pipeline(v.pipeline, registry(), options);
  ASSERT_TRUE(result.ok) << (result.failure ? result.failure->str() : "");
  const auto& m = result.metrics;
  const auto& coarse = m.at("coarse_error");
  const auto& precise = m.at("precise_error");
  const auto& gate = m.at("gate_left");
  std::cout << "[ figures  ] hierarchical: coarse " << coarse.at("matched_count") << " frames, max "
            << coarse.at("max_error_mm") << " mm; precise " << precise.at("matched_count") << " frames, mean "
            << precise.at("mean_error_mm") << " mm, max " << precise.at("max_error_mm") << " mm; gate passed "
            << gate.at("passed_count") << ", held " << gate.at("held_count") << "\n";
  ASSERT_EQ(result.profile_switches.size(), 1u);
  EXPECT_EQ(result.profile_switches[0].from, "coarse");
  EXPECT_EQ(result.profile_switches[0].to, "precise");
  EXPECT_LT(result.profile_switches[0].reading, 0.5);
  EXPECT_EQ(gate.at("opened_count"), 1);
  EXPECT_EQ(gate.at("passed_count") + gate.at("held_count"), 50);
  EXPECT_GE(gate.at("held_count"), 20) << "the head chain is skipped far from the table";
  EXPECT_GE(gate.at("passed_count"), 15);
  EXPECT_EQ(m.at("precise/match").at("frames_count"), gate.at("passed_count"));
  EXPECT_EQ(precise.at("matched_count"), gate.at("passed_count"));
  EXPECT_LT(precise.at("max_error_mm"), 5.0);
  EXPECT_EQ(precise.at("success"), 1);
  EXPECT_LT(coarse.at("max_error_mm"), 20.0);
  // The plate's angle in the robot frame on the precise frames: measured mean 0.18 deg, max 0.94 deg
  // (the issue: <= 1 deg); every precise frame measured one.
  const auto& angle = m.at("angle_error");
  std::cout << "[ figures  ] hierarchical angle: " << angle.at("matched_count") << " frames, mean "
            << angle.at("mean_error_deg") << " deg, max " << angle.at("max_error_deg") << " deg\n";
  EXPECT_EQ(angle.at("frames_count"), gate.at("passed_count"));
  EXPECT_EQ(angle.at("missed_count"), 0);
  EXPECT_LT(angle.at("mean_error_deg"), 0.5);
  EXPECT_LT(angle.at("max_error_deg"), 1.0);
}

// plate-detect.yaml: colour and shape regions of the plate fused (Eq. 6), the plate's angle from
// its edge lines in the robot frame. Measured (header of the pipeline): 14 fused regions, the angle
// in those 14 frames mean 0.05 deg, max 0.29 deg; every parked frame (10) has its angle. Bounds:
// the 1 deg on the largest error, a fifth of it on the mean.
TEST(ServiceRobotPipelines, PlateDetectAngleWithinOneDegree) {
  ScratchDir dir;
  const auto m = run_metrics(kDir / "plate-detect.yaml", dir.path());
  ASSERT_FALSE(m.empty());
  const auto& error = m.at("angle_error");
  const auto& fuse = m.at("plate");
  std::cout << "[ figures  ] plate detect: colour regions in " << m.at("plate_colour").at("frames_with_region_count")
            << " frames, shape matches in " << m.at("plate_shape").at("frames_with_match_count") << "; fused kept "
            << fuse.at("kept_count") << ", dropped " << fuse.at("dropped_count") << "; angle in " << error.at("matched_count")
            << " frames, mean " << error.at("mean_error_deg") << " deg, max " << error.at("max_error_deg") << " deg, rmse "
            << error.at("rmse_deg") << " deg\n";
  EXPECT_EQ(error.at("frames_count"), 50);
  EXPECT_GE(error.at("matched_count"), 10) << "every frame at the table";
  EXPECT_EQ(error.at("matched_count") + error.at("missed_count"), 50);
  EXPECT_LE(error.at("max_error_deg"), 1.0);
  EXPECT_LE(error.at("mean_error_deg"), 0.2);
  EXPECT_GT(fuse.at("dropped_count"), 0) << "colour regions the shape does not confirm";
  EXPECT_EQ(fuse.at("kept_count"), m.at("plate_angle").at("measured_count")) << "an angle for every fused region";
}
