// io.image_sequence through the one-stage harness: order, colour modes, selection, looping, and
// every error a user can cause.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Image;

// A 4x3 gray PNG whose every pixel is `value`: the value identifies the file after reading.
void write_marker_png(const fs::path& file, int value) {
  ASSERT_TRUE(cv::imwrite(file.string(), cv::Mat(3, 4, CV_8UC1, cv::Scalar(value))));
}

std::string sequence_yaml(const std::string& params) {
  return "stage: io.image_sequence\nparams: " + params + "\n";
}

// Runs the source to its end (at most `limit` frames) and returns the marker value of each frame.
std::vector<int> markers(visionpipe::testing::StageHarness& h, int limit = 100) {
  for (int i = 0; i < limit && h.run_frame(); ++i) {
  }
  std::vector<int> values;
  for (const auto& image : h.outputs_as<Image>("image")) values.push_back(image->mat.at<uchar>(0, 0));
  return values;
}

TEST(ImageSequence, GlobIsSortedInNaturalOrder) {
  ScratchDir dir;
  for (int v : {10, 2, 1, 33}) write_marker_png(dir / cv::format("f%d.png", v), v);
  write_text(dir / "notes.txt", "not matched by the glob");
  auto h = make_stage(sequence_yaml("{pattern: \"" + dir.str() + "/f*.png\"}"), dir.path());
  EXPECT_EQ(markers(h), (std::vector<int>{1, 2, 10, 33}));
  h.close();
  EXPECT_EQ(h.metrics().values.at("frames_count"), 4);
}

TEST(ImageSequence, RelativePatternResolvesAgainstThePipelineFolder) {
  ScratchDir dir;
  fs::create_directories(dir / "frames");
  write_marker_png(dir / "frames/a.png", 7);
  auto h = make_stage(sequence_yaml("{pattern: \"frames/*.png\"}"), dir.path());
  EXPECT_EQ(markers(h), (std::vector<int>{7}));
}

TEST(ImageSequence, FilesListKeepsItsOrderAndStampsCameraAndTimestamps) {
  ScratchDir dir;
  for (int v : {1, 2, 3}) write_marker_png(dir / (std::to_string(v) + ".png"), v);
  auto h = make_stage(sequence_yaml("{files: [3.png, 1.png, 2.png], camera: left, fps: 4}"), dir.path());
  EXPECT_EQ(markers(h), (std::vector<int>{3, 1, 2}));
  const auto& packets = h.outputs("image");
  ASSERT_EQ(packets.size(), 3u);
  for (size_t i = 0; i < packets.size(); ++i) {
    EXPECT_EQ(packets[i].frame_index(), i);
    EXPECT_EQ(packets[i].timestamp_ns(), static_cast<std::int64_t>(i) * 250'000'000) << "frame " << i;
    EXPECT_EQ(packets[i].as<Image>()->camera, "left");
  }
}

TEST(ImageSequence, EmitsEndOfStreamAfterTheLastFile) {
  ScratchDir dir;
  write_marker_png(dir / "only.png", 5);
  auto h = make_stage(sequence_yaml("{pattern: \"" + dir.str() + "/*.png\"}"), dir.path());
  EXPECT_TRUE(h.run_frame());
  EXPECT_FALSE(h.run_frame());
  EXPECT_EQ(h.outputs("image").size(), 1u);
}

TEST(ImageSequence, StartAndStepSelectFiles) {
  ScratchDir dir;
  for (int v = 0; v < 7; ++v) write_marker_png(dir / ("img" + std::to_string(v) + ".png"), v);
  auto h = make_stage(sequence_yaml("{pattern: \"" + dir.str() + "/img*.png\", start: 1, step: 3}"), dir.path());
  EXPECT_EQ(markers(h), (std::vector<int>{1, 4}));
}

TEST(ImageSequence, LoopRestartsWithIncreasingTimestamps) {
  ScratchDir dir;
  write_marker_png(dir / "a.png", 1);
  write_marker_png(dir / "b.png", 2);
  auto h = make_stage(sequence_yaml("{pattern: \"" + dir.str() + "/*.png\", loop: true, fps: 10}"), dir.path());
  EXPECT_EQ(markers(h, 5), (std::vector<int>{1, 2, 1, 2, 1}));
  EXPECT_EQ(h.outputs("image").back().timestamp_ns(), 400'000'000);
}

TEST(ImageSequence, ColorModes) {
  ScratchDir dir;
  const cv::Mat bgr(2, 3, CV_8UC3, cv::Scalar(10, 100, 200));
  ASSERT_TRUE(cv::imwrite((dir / "c.png").string(), bgr));
  cv::Mat deep(2, 3, CV_16UC1, cv::Scalar(40000));
  ASSERT_TRUE(cv::imwrite((dir / "d.png").string(), deep));

  auto color = make_stage(sequence_yaml("{files: [c.png], color: color}"), dir.path());
  color.run_frame();
  const cv::Mat& c = color.outputs_as<Image>("image").at(0)->mat;
  ASSERT_EQ(c.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(c, bgr, cv::NORM_INF), 0);

  auto gray = make_stage(sequence_yaml("{files: [c.png], color: gray}"), dir.path());
  gray.run_frame();
  const cv::Mat& g = gray.outputs_as<Image>("image").at(0)->mat;
  ASSERT_EQ(g.type(), CV_8UC1);
  cv::Mat expected_gray;
  cv::cvtColor(bgr, expected_gray, cv::COLOR_BGR2GRAY);
  EXPECT_LE(cv::norm(g, expected_gray, cv::NORM_INF), 1);  // imread's own conversion may round differently

  auto unchanged = make_stage(sequence_yaml("{files: [d.png], color: unchanged}"), dir.path());
  unchanged.run_frame();
  const cv::Mat& u = unchanged.outputs_as<Image>("image").at(0)->mat;
  ASSERT_EQ(u.type(), CV_16UC1);
  EXPECT_EQ(u.at<std::uint16_t>(0, 0), 40000);

  auto as_color = make_stage(sequence_yaml("{files: [d.png]}"), dir.path());
  as_color.run_frame();
  EXPECT_EQ(as_color.outputs_as<Image>("image").at(0)->mat.type(), CV_8UC3);
}

TEST(ImageSequence, UnreadableFileNamesTheFileAndTheFrame) {
  ScratchDir dir;
  write_marker_png(dir / "a0.png", 1);
  write_text(dir / "a1.png", "this is text, not a PNG");
  auto h = make_stage(sequence_yaml("{pattern: \"" + dir.str() + "/a*.png\"}"), dir.path());
  EXPECT_TRUE(h.run_frame());
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find((dir / "a1.png").string()), std::string::npos) << message;
  EXPECT_NE(message.find("frame 1"), std::string::npos) << message;
}

TEST(ImageSequence, EmptyGlobNamesThePattern) {
  ScratchDir dir;
  const std::string pattern = dir.str() + "/*.png";
  auto h = make_stage(sequence_yaml("{pattern: \"" + pattern + "\"}"), dir.path());
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find(pattern), std::string::npos) << message;
  EXPECT_NE(message.find("matches no file"), std::string::npos) << message;
}

TEST(ImageSequence, FolderInsteadOfGlobSuggestsAGlob) {
  ScratchDir dir;
  auto h = make_stage(sequence_yaml("{pattern: \"" + dir.str() + "\"}"), dir.path());
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("is a folder"), std::string::npos) << message;
}

TEST(ImageSequence, MissingListedFileIsNamedAtOpen) {
  ScratchDir dir;
  write_marker_png(dir / "a.png", 1);
  auto h = make_stage(sequence_yaml("{files: [a.png, missing.png]}"), dir.path());
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("files[1]"), std::string::npos) << message;
  EXPECT_NE(message.find((dir / "missing.png").string()), std::string::npos) << message;
  EXPECT_TRUE(h.outputs("image").empty());
}

TEST(ImageSequence, StartPastTheEndIsAnError) {
  ScratchDir dir;
  write_marker_png(dir / "a.png", 1);
  auto h = make_stage(sequence_yaml("{files: [a.png], start: 1}"), dir.path());
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("start = 1"), std::string::npos) << message;
}

struct BadParamsCase {
  const char* name;
  const char* params;
  const char* expected;  // a piece of the message
};

// Every case must be refused when the stage is built, with a message holding `expected`.
TEST(ImageSequence, BadParamsAreRefusedWithTheKeyAndReason) {
  const BadParamsCase cases[] = {
      {"both_pattern_and_files", "{pattern: \"*.png\", files: [a.png]}", "not both"},
      {"neither", "{}", "set `pattern`"},
      {"fps_zero", "{pattern: \"*.png\", fps: 0}", "greater than 0"},
      {"fps_negative", "{pattern: \"*.png\", fps: -5}", "fps"},
      {"color_unknown", "{pattern: \"*.png\", color: grey}", "gray"},
      {"step_zero", "{pattern: \"*.png\", step: 0}", "step"},
      {"start_negative", "{pattern: \"*.png\", start: -1}", "start"},
      {"loop_not_bool", "{pattern: \"*.png\", loop: sometimes}", "loop"},
      {"unknown_key", "{pattern: \"*.png\", pattrn: x}", "pattrn"}};
  ScratchDir dir;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string message = error_of([&] { make_stage(sequence_yaml(c.params), dir.path()); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

}  // namespace
