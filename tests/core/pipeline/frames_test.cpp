// The `frames:` block: its syntax (translation, rpy, rpy_deg, quaternion, dynamic), what a file
// that extends another inherits, and every mistake at its file:line:col naming the frames (a
// frame with two parents, a cycle, a non-finite value, a bad quaternion, an unknown frame named
// by a frame parameter).
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pipeline_test_util.hpp"

namespace visionpipe::test {
namespace {

using ::testing::HasSubstr;

constexpr const char* kNodes = R"(
nodes:
  - id: cam
    stage: test.camera
    params: {pattern: "*.png"}
  - id: reframe
    stage: test.reframe
    params: {target_frame: body}
    inputs: {image: cam.image}
)";

class FramesBlockTest : public PipelineTest {};

TEST_F(FramesBlockTest, EntriesGiveTheTransformsOfTheTree) {
  const auto result = validate_text(std::string(R"(frames:
  - {child: camera, parent: body, translation: [0.1, 0.05, 0], rpy_deg: [-90, 0, -90]}
  - {child: imu, parent: body, quaternion: [0, 0, 0.7071068, 0.7071068]}
  - {child: mast, parent: body, rpy: [0, 0, 3.141592653589793]}
  - {child: body, parent: world, dynamic: true}
)") + kNodes);
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  const auto& frames = result.pipeline.frames;
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[0].transform.from_frame, "camera");
  EXPECT_EQ(frames[0].transform.to_frame, "body");
  EXPECT_EQ(frames[0].origin, (data_dir() / "inline.yaml").string() + ":2:5");
  // The camera's optical axis (z) looks along body x; its x (right) along body -y.
  const FrameTree tree(frames);
  const cv::Point3d ahead = tree.lookup("body", "camera", 0).apply({0, 0, 2});
  EXPECT_NEAR(ahead.x, 2.1, 1e-12);
  EXPECT_NEAR(ahead.y, 0.05, 1e-12);
  const cv::Point3d imu_x = tree.lookup("body", "imu", 0).apply({1, 0, 0});
  EXPECT_NEAR(imu_x.y, 1, 1e-6);  // yaw 90 deg
  EXPECT_NEAR(tree.lookup("body", "mast", 0).apply({1, 0, 0}).x, -1, 1e-12);
  EXPECT_TRUE(frames[3].dynamic);
  EXPECT_TRUE(tree.has_frame("world"));
}

// {rig: file, parent}: one frame per camera of a rig file (sim.scene's layout), its optical frame at
// its pose on the body; what the rig cannot give as a fixed pose is refused at the camera's line.
TEST_F(FramesBlockTest, ARigFileGivesEachCamerasFrame) {
  const auto result = validate_text(std::string("frames:\n  - {rig: subgraph/rig_poses.yaml, parent: body}\n") + kNodes);
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  const auto& frames = result.pipeline.frames;
  ASSERT_EQ(frames.size(), 2u);
  const FrameTree tree(frames);
  // front: at (0.1, 0.05, 0), looking along body x: its optical z is body x, its x is body -y.
  const cv::Point3d ahead = tree.lookup("body", "front", 0).apply({0, 0, 2});
  EXPECT_NEAR(ahead.x, 2.1, 1e-12);
  EXPECT_NEAR(ahead.y, 0.05, 1e-12);
  EXPECT_NEAR(tree.lookup("body", "front", 0).apply({1, 0, 0}).y, 0.05 - 1, 1e-12);
  // left: yaw 90 deg, pitched down 30 deg: its optical axis is (0, cos 30, -sin 30) in the body.
  const cv::Point3d axis = tree.lookup("body", "left", 0).apply({0, 0, 1}) - tree.lookup("body", "left", 0).apply({0, 0, 0});
  EXPECT_NEAR(axis.x, 0, 1e-12);
  EXPECT_NEAR(axis.y, std::cos(M_PI / 6), 1e-12);
  EXPECT_NEAR(axis.z, -std::sin(M_PI / 6), 1e-12);
  const auto stick = validate_text(std::string("frames:\n  - {rig: subgraph/rig_stick.yaml}\n") + kNodes);
  const std::string all = core::format_diagnostics(stick.diagnostics);
  EXPECT_THAT(all, HasSubstr("rig_stick.yaml:6:7: error: key 'rig': camera 'on_a_stick' of rig file"));
  EXPECT_THAT(all, HasSubstr("is not a fixed {position, roll_deg, pitch_deg, yaw_deg} pose on the body"));
  const auto missing = validate_text(std::string("frames:\n  - {rig: absent.yaml}\n") + kNodes);
  EXPECT_THAT(core::format_diagnostics(missing.diagnostics), HasSubstr("inline.yaml:2:11: error: key 'rig': frames entry: cannot read rig file"));
}

// prefix: one rig file for several robots (r2/rgb on r2/body); a camera with no pose sits at the
// parent's origin, a pose without a position at the origin too.
TEST_F(FramesBlockTest, APrefixNamesEachRobotsCamerasAndPosesMayBeLeftOut) {
  const auto result =
      validate_text(std::string("frames:\n  - {rig: subgraph/rig_no_pose.yaml, prefix: r2/, parent: r2/body}\n"
                                "  - {child: r2/body, parent: body}\n") + kNodes);
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  const FrameTree tree(result.pipeline.frames);
  EXPECT_TRUE(tree.has_frame("r2/rgb"));
  EXPECT_FALSE(tree.has_frame("rgb"));
  EXPECT_NEAR(tree.lookup("r2/body", "r2/rgb", 0).apply({0, 0, 2}).x, 2.0, 1e-12) << "looking along body x";
  EXPECT_NEAR(tree.lookup("r2/body", "r2/tof", 0).apply({0, 0, 2}).y, 2.0, 1e-12) << "yaw 90: along body y";
  const auto bad = validate_text(std::string("frames:\n  - {rig: subgraph/rig_no_pose.yaml, prefix: [r2]}\n") + kNodes);
  EXPECT_THAT(core::format_diagnostics(bad.diagnostics), HasSubstr("'prefix' is text"));
  const auto typo = validate_text(std::string("frames:\n  - {rig: subgraph/rig_no_pose.yaml, prefx: r2/}\n") + kNodes);
  EXPECT_THAT(core::format_diagnostics(typo.diagnostics), HasSubstr("did you mean prefix?"));
}

TEST_F(FramesBlockTest, ADerivedFileReplacesTheBaseEntryOfTheSameChild) {
  const auto result = validate_file("frames/derived.yaml");
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  const FrameTree tree(result.pipeline.frames);
  EXPECT_NEAR(tree.lookup("body", "camera", 0).apply({0, 0, 0}).x, 0.3, 1e-12);  // the derived file's
  EXPECT_NEAR(tree.lookup("body", "imu", 0).apply({0, 0, 0}).z, 0.1, 1e-12);     // the base's
}

struct FrameCase {
  std::string name;
  std::string frames;  // the block, from line 1
  int line, column;
  std::string key;
  std::string message_part;
};

void PrintTo(const FrameCase& c, std::ostream* os) { *os << c.name; }

class FrameMistakeTest : public PipelineTest, public ::testing::WithParamInterface<FrameCase> {};

TEST_P(FrameMistakeTest, IsAnErrorAtItsLineNamingTheFrames) {
  const FrameCase& c = GetParam();
  const auto result = validate_text(c.frames + kNodes);
  ASSERT_FALSE(result.ok());
  const core::Diagnostic* d = find_diagnostic(result.diagnostics, core::kind::kFrames);
  ASSERT_NE(d, nullptr) << core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(count_errors(result.diagnostics), 1u) << core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(d->loc.line, c.line) << d->message;
  EXPECT_EQ(d->loc.column, c.column) << d->message;
  EXPECT_EQ(d->key, c.key);
  EXPECT_THAT(d->message, HasSubstr(c.message_part));
}

INSTANTIATE_TEST_SUITE_P(
    Frames, FrameMistakeTest,
    ::testing::Values(
        FrameCase{"two_parents",
                  "frames:\n  - {child: camera, parent: body}\n  - {child: camera, parent: mast}\n", 3, 5, "frames",
                  "frame 'camera' has two parents: 'body' (" + (data_dir() / "inline.yaml").string() +
                      ":2:5) and 'mast' here"},
        FrameCase{"cycle",
                  "frames:\n  - {child: a, parent: b}\n  - {child: b, parent: c}\n  - {child: c, parent: a}\n", 4, 5,
                  "frames", "the transforms form a cycle: 'a' -> 'b' -> 'c' -> 'a'"},
        FrameCase{"not_finite", "frames:\n  - {child: camera, parent: body, translation: [.nan, 0, 0]}\n", 2, 5,
                  "frames", "'camera' -> 'body' has a non-finite value"},
        FrameCase{"own_parent", "frames:\n  - {child: body, parent: body}\n", 2, 5, "frames",
                  "frame 'body' cannot be its own parent"},
        FrameCase{"quaternion_norm", "frames:\n  - {child: imu, parent: body, quaternion: [0, 0, 1, 1]}\n", 2, 44,
                  "quaternion", "must have length 1, got 1.41421356237"},
        FrameCase{"two_rotations", "frames:\n  - {child: imu, parent: body, rpy: [0, 0, 1], rpy_deg: [0, 0, 1]}\n", 2,
                  48, "rpy_deg", "give one rotation: 'rpy' and 'rpy_deg' are both written"},
        FrameCase{"short_translation", "frames:\n  - {child: imu, parent: body, translation: [1, 2]}\n", 2, 45,
                  "translation", "'translation' must be a list of 3 numbers"},
        FrameCase{"unknown_key", "frames:\n  - {child: imu, parent: body, rotation: [1, 2, 3]}\n", 2, 32, "rotation",
                  "unknown key 'rotation'"},
        FrameCase{"no_parent", "frames:\n  - {child: imu, translation: [1, 2, 3]}\n", 2, 5, "parent",
                  "'parent' is missing"},
        FrameCase{"dynamic_with_value", "frames:\n  - {child: body, parent: world, dynamic: true, translation: [1, 0, 0]}\n",
                  2, 5, "dynamic", "is dynamic (a stage gives its value at run time): it takes no translation"},
        FrameCase{"not_a_list", "frames: {child: imu, parent: body}\n", 1, 9, "frames", "'frames' must be a list"},
        // A frame parameter naming a frame the tree does not have (here the node's default, 'body').
        FrameCase{"unknown_frame_param", "frames:\n  - {child: camera, parent: bdy}\n", 10, 28, "target_frame",
                  "parameter 'target_frame' names frame 'body', which the pipeline's frame tree does not have "
                  "(frames: bdy, camera); declare it"}),
    [](const ::testing::TestParamInfo<FrameCase>& info) { return info.param.name; });

TEST_F(FramesBlockTest, AFrameParameterNeedsADeclaredFrameEvenWithoutABlock) {
  const auto result = validate_text(kNodes);
  ASSERT_FALSE(result.ok());
  const core::Diagnostic* d = find_diagnostic(result.diagnostics, core::kind::kFrames, "reframe", "target_frame");
  ASSERT_NE(d, nullptr) << core::format_diagnostics(result.diagnostics);
  EXPECT_THAT(d->message, HasSubstr("the pipeline declares no frames"));
  EXPECT_EQ(d->loc.line, 8);
  EXPECT_EQ(d->loc.column, 28);
  // Declared, also as the parent of a dynamic edge only: valid.
  EXPECT_TRUE(validate_text(std::string("frames:\n  - {child: body, parent: world, dynamic: true}\n") + kNodes).ok());
}

TEST_F(FramesBlockTest, ASubgraphDeclaresNoFrames) {
  const auto result = validate_file("frames/uses_subgraph_with_frames.yaml");
  const core::Diagnostic* d = find_diagnostic(result.diagnostics, core::kind::kFrames);
  ASSERT_NE(d, nullptr) << core::format_diagnostics(result.diagnostics);
  EXPECT_THAT(d->message, HasSubstr("a subgraph declares no frames: declare them in the top-level pipeline"));
  EXPECT_THAT(d->loc.file, HasSubstr("subgraph_with_frames.yaml"));
  EXPECT_EQ(d->loc.line, 4);
}

}  // namespace
}  // namespace visionpipe::test
