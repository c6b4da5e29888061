// io.image_writer through the one-stage harness: selection, names, formats, complete files.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Image;

std::string writer_yaml(const std::string& params) { return "stage: io.image_writer\nparams: " + params + "\n"; }

// A small image whose pixels depend on `seed`, so files of different frames differ.
cv::Mat pattern_image(int seed, int type = CV_8UC3) {
  cv::Mat m(6, 8, type);
  cv::randu(m, cv::Scalar::all(seed), cv::Scalar::all(seed + 50));
  return m;
}

TEST(ImageWriter, WritesEveryNthFrameAsCompleteFiles) {
  ScratchDir dir;
  auto h = make_stage(writer_yaml("{directory: out, every: 2}"), dir.path());
  std::vector<cv::Mat> sent;
  for (int k = 0; k < 5; ++k) {
    sent.push_back(pattern_image(10 * k));
    h.push("image", Image{sent.back(), "left"});
    h.run_frame();
  }
  h.close();
  // Frames 0, 2 and 4 only, and no temporary file left behind.
  EXPECT_EQ(entries(dir / "out"),
            (std::vector<std::string>{"frame_000000.png", "frame_000002.png", "frame_000004.png"}));
  for (int k : {0, 2, 4}) {
    const cv::Mat back = cv::imread((dir / "out" / ("frame_00000" + std::to_string(k) + ".png")).string(),
                                    cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(back.empty()) << "frame " << k;
    EXPECT_EQ(cv::norm(back, sent[k], cv::NORM_INF), 0) << "PNG is lossless; frame " << k;
  }
  EXPECT_EQ(h.metrics().values.at("images_written_count"), 3);
}

TEST(ImageWriter, FilenamePatternWithCameraAndUnpaddedIndex) {
  ScratchDir dir;
  auto h = make_stage(writer_yaml("{filename: \"{camera}-{index}.bmp\"}"), dir.path());
  for (int k = 0; k < 11; ++k) {
    h.push("image", Image{pattern_image(k), "cam3"});
    h.run_frame();
  }
  h.close();
  const auto names = entries(dir.path());
  ASSERT_EQ(names.size(), 11u);
  EXPECT_EQ(names.front(), "cam3-0.bmp");
  EXPECT_TRUE(std::find(names.begin(), names.end(), "cam3-10.bmp") != names.end());
}

TEST(ImageWriter, JpegFollowsTheExtensionAndQuality) {
  ScratchDir dir;
  const cv::Mat image = pattern_image(0);
  auto low = make_stage(writer_yaml("{directory: low, filename: \"f{index}.jpg\", jpeg_quality: 5}"), dir.path());
  auto high = make_stage(writer_yaml("{directory: high, filename: \"f{index}.jpg\", jpeg_quality: 100}"), dir.path());
  for (auto* h : {&low, &high}) {
    h->push("image", Image{image, ""});
    h->run_frame();
    h->close();
  }
  const cv::Mat back = cv::imread((dir / "high/f0.jpg").string());
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.size(), image.size());
  EXPECT_LT(fs::file_size(dir / "low/f0.jpg"), fs::file_size(dir / "high/f0.jpg"));
}

TEST(ImageWriter, NoFramesNoFiles) {
  ScratchDir dir;
  auto h = make_stage(writer_yaml("{directory: out}"), dir.path());
  h.close();
  EXPECT_TRUE(entries(dir / "out").empty());
  EXPECT_EQ(h.metrics().values.at("images_written_count"), 0);
}

TEST(ImageWriter, FloatImageToPngIsRefusedNotSaturated) {
  ScratchDir dir;
  auto h = make_stage(writer_yaml("{}"), dir.path());
  h.push("image", Image{cv::Mat(4, 4, CV_32FC1, cv::Scalar(0.5)), ""});
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("frame 0"), std::string::npos) << message;
  EXPECT_NE(message.find((dir / "frame_000000.png").string()), std::string::npos) << message;
  EXPECT_NE(message.find("CV_32F"), std::string::npos) << message;
  EXPECT_TRUE(entries(dir.path()).empty());
}

TEST(ImageWriter, TwoChannelImageIsRefusedWithTheFile) {
  ScratchDir dir;
  auto h = make_stage(writer_yaml("{filename: \"x{index}.png\"}"), dir.path());
  h.push("image", Image{cv::Mat(4, 4, CV_8UC2, cv::Scalar(1, 2)), ""});
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("x0.png"), std::string::npos) << message;
  EXPECT_NE(message.find("2 channel"), std::string::npos) << message;
}

TEST(ImageWriter, FolderThatCannotBeCreatedIsNamed) {
  ScratchDir dir;
  write_text(dir / "blocker", "a file where the folder should be");
  auto h = make_stage(writer_yaml("{directory: blocker/sub}"), dir.path());
  h.push("image", Image{pattern_image(0), ""});
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find((dir / "blocker/sub").string()), std::string::npos) << message;
}

struct BadParamsCase {
  const char* name;
  const char* params;
  const char* expected;
};

// Every case must be refused when the stage is built, with a message holding `expected`.
TEST(ImageWriter, BadParamsAreRefusedWithTheKeyAndReason) {
  const BadParamsCase cases[] = {
      {"every_zero", "{every: 0}", "every"},
      {"jpeg_quality_above_100", "{jpeg_quality: 101}", "jpeg_quality"},
      {"png_compression_above_9", "{png_compression: 10}", "png_compression"},
      {"filename_without_index", "{filename: out.png}", "must contain {index}"},
      {"filename_with_folder", "{filename: \"a/{index}.png\"}", "without '/'"},
      {"filename_unknown_field", "{filename: \"{frame}.png\"}", "unknown placeholder"},
      {"filename_bad_width", "{filename: \"{index:6}.png\"}", "{index:0N}"},
      {"filename_unclosed", "{filename: \"{index.png\"}", "unclosed"},
      {"filename_no_extension", "{filename: \"f{index}\"}", "extension"},
      {"filename_unknown_format", "{filename: \"f{index}.xyz\"}", ".xyz"}};
  ScratchDir dir;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string message = error_of([&] { make_stage(writer_yaml(c.params), dir.path()); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

}  // namespace
