// The image plugin's stages through the one-stage harness.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Image;
using visionpipe::Metrics;
using visionpipe::Packet;

std::string stage_yaml(const std::string& stage, const std::string& params) {
  return "stage: " + stage + "\nparams: " + params + "\n";
}

// One frame of one stage. Keeps the harness alive as long as the output is used: packets made
// by a plugin carry deleters from its library, which must stay loaded until they are gone.
class OneFrame {
 public:
  OneFrame(const std::string& stage, const std::string& params, const cv::Mat& input)
      : harness_(make_stage(stage_yaml(stage, params), dir_.path())) {
    harness_.push("image", Image{input, "cam"});
    harness_.run_frame();
  }
  // The single packet the frame produced on `port`.
  template <class T>
  std::shared_ptr<const T> out(const std::string& port) const {
    const auto& packets = harness_.outputs(port);
    if (packets.size() != 1) ADD_FAILURE() << "expected 1 packet on " << port << ", got " << packets.size();
    return packets.empty() ? nullptr : packets.front().as<T>();
  }
  std::shared_ptr<const Image> image() const { return out<Image>("image"); }

 private:
  ScratchDir dir_;
  visionpipe::testing::StageHarness harness_;
};

// --- image.convert --------------------------------------------------------------------------

TEST(Convert, BgrToGray) {
  const cv::Mat bgr(2, 2, CV_8UC3, cv::Scalar(10, 100, 200));
  const OneFrame frame("image.convert", "{to: gray}", bgr);
  const auto out = frame.image();
  ASSERT_EQ(out->mat.type(), CV_8UC1);
  EXPECT_EQ(out->camera, "cam");
  // ITU-R BT.601 weights: 0.114 B + 0.587 G + 0.299 R.
  EXPECT_NEAR(out->mat.at<uchar>(0, 0), 0.114 * 10 + 0.587 * 100 + 0.299 * 200, 1.0);
}

TEST(Convert, GrayAndBgraToBgr) {
  const OneFrame gray_frame("image.convert", "{to: bgr}", cv::Mat(2, 2, CV_8UC1, cv::Scalar(77)));
  const auto from_gray = gray_frame.image();
  ASSERT_EQ(from_gray->mat.type(), CV_8UC3);
  EXPECT_EQ(from_gray->mat.at<cv::Vec3b>(1, 1), cv::Vec3b(77, 77, 77));
  const OneFrame bgra_frame("image.convert", "{to: bgr}", cv::Mat(2, 2, CV_8UC4, cv::Scalar(1, 2, 3, 4)));
  const auto from_bgra = bgra_frame.image();
  ASSERT_EQ(from_bgra->mat.type(), CV_8UC3);
  EXPECT_EQ(from_bgra->mat.at<cv::Vec3b>(0, 0), cv::Vec3b(1, 2, 3));
}

TEST(Convert, AlreadyInTheLayoutPassesTheSamePayload) {
  ScratchDir dir;
  auto h = make_stage(stage_yaml("image.convert", "{to: gray}"), dir.path());
  const Packet in = Packet::make(Image{cv::Mat(2, 2, CV_8UC1, cv::Scalar(5)), "cam"});
  h.push("image", in);
  h.run_frame();
  ASSERT_EQ(h.outputs("image").size(), 1u);
  EXPECT_EQ(h.outputs("image")[0].payload_address(), in.payload_address());
}

TEST(Convert, TwoChannelImageIsAnErrorNamingTheFrame) {
  ScratchDir dir;
  auto h = make_stage(stage_yaml("image.convert", "{to: gray}"), dir.path());
  h.push("image", Image{cv::Mat(2, 2, CV_8UC2), ""});
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("frame 0"), std::string::npos) << message;
  EXPECT_NE(message.find("2 channels"), std::string::npos) << message;
}

// --- image.resize ---------------------------------------------------------------------------

TEST(Resize, ScaleWidthHeightAndAspect) {
  const cv::Mat in(60, 80, CV_8UC1, cv::Scalar(9));
  EXPECT_EQ(OneFrame("image.resize", "{scale: 0.5}", in).image()->mat.size(), cv::Size(40, 30));
  EXPECT_EQ(OneFrame("image.resize", "{scale: 2, interpolation: nearest}", in).image()->mat.size(),
            cv::Size(160, 120));
  EXPECT_EQ(OneFrame("image.resize", "{width: 20}", in).image()->mat.size(), cv::Size(20, 15));
  EXPECT_EQ(OneFrame("image.resize", "{height: 15}", in).image()->mat.size(), cv::Size(20, 15));
  EXPECT_EQ(OneFrame("image.resize", "{width: 10, height: 50}", in).image()->mat.size(), cv::Size(10, 50));
  const OneFrame area_frame("image.resize", "{scale: 0.25, interpolation: area}", in);
  const auto area = area_frame.image();
  EXPECT_EQ(area->mat.at<uchar>(0, 0), 9);  // a flat image stays flat
  EXPECT_EQ(area->camera, "cam");
}

TEST(Resize, ScaleOnePassesTheSamePayload) {
  ScratchDir dir;
  auto h = make_stage(stage_yaml("image.resize", "{}"), dir.path());
  const Packet in = Packet::make(Image{cv::Mat(4, 4, CV_8UC1), "cam"});
  h.push("image", in);
  h.run_frame();
  ASSERT_EQ(h.outputs("image").size(), 1u);
  EXPECT_EQ(h.outputs("image")[0].payload_address(), in.payload_address());
}

// --- image.canny ----------------------------------------------------------------------------

TEST(Canny, FindsTheStepEdgeAndNothingElse) {
  cv::Mat step(32, 32, CV_8UC1, cv::Scalar(0));
  step.colRange(16, 32).setTo(200);
  const OneFrame frame("image.canny", "{low_threshold: 50, high_threshold: 150}", step);
  const auto out = frame.image();
  ASSERT_EQ(out->mat.type(), CV_8UC1);
  ASSERT_EQ(out->mat.size(), step.size());
  int edge_pixels = 0;
  for (int y = 0; y < out->mat.rows; ++y) {
    for (int x = 0; x < out->mat.cols; ++x) {
      const uchar v = out->mat.at<uchar>(y, x);
      ASSERT_TRUE(v == 0 || v == 255) << "at " << x << "," << y;
      if (v == 255) {
        ++edge_pixels;
        EXPECT_TRUE(x == 15 || x == 16) << "edge away from the step at " << x << "," << y;
      }
    }
  }
  EXPECT_GE(edge_pixels, 30);  // (nearly) the whole column
}

TEST(Canny, SixteenBitImageIsAnError) {
  ScratchDir dir;
  auto h = make_stage(stage_yaml("image.canny", "{}"), dir.path());
  h.push("image", Image{cv::Mat(8, 8, CV_16UC1, cv::Scalar(0)), ""});
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("8-bit"), std::string::npos) << message;
  EXPECT_NE(message.find("CV_16U"), std::string::npos) << message;
}

// --- image.statistics -----------------------------------------------------------------------

TEST(Statistics, MeanStddevMinMaxPoolingChannels) {
  const cv::Mat gray = (cv::Mat_<uchar>(2, 2) << 0, 10, 20, 30);
  const OneFrame gray_frame("image.statistics", "{}", gray);
  const auto g = gray_frame.out<Metrics>("metrics");
  EXPECT_DOUBLE_EQ(g->values.at("mean_intensity_dn"), 15.0);
  EXPECT_NEAR(g->values.at("stddev_intensity_dn"), std::sqrt(125.0), 1e-9);  // population stddev
  EXPECT_EQ(g->values.at("min_intensity_dn"), 0);
  EXPECT_EQ(g->values.at("max_intensity_dn"), 30);
  EXPECT_EQ(g->values.size(), 4u);

  const cv::Mat bgr(1, 2, CV_8UC3, cv::Scalar(0, 0, 60));  // samples 0, 0, 60, 0, 0, 60
  const OneFrame bgr_frame("image.statistics", "{}", bgr);
  const auto c = bgr_frame.out<Metrics>("metrics");
  EXPECT_DOUBLE_EQ(c->values.at("mean_intensity_dn"), 20.0);
  EXPECT_EQ(c->values.at("max_intensity_dn"), 60);
}

TEST(Statistics, EmptyImageIsAnError) {
  ScratchDir dir;
  auto h = make_stage(stage_yaml("image.statistics", "{}"), dir.path());
  h.push("image", Image{cv::Mat(), ""});
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("empty"), std::string::npos) << message;
}

// --- bad parameters, all stages ---------------------------------------------------------------

struct BadParamsCase {
  const char* name;
  const char* stage;
  const char* params;
  const char* expected;
};

// Every case must be refused when the stage is built, with a message holding `expected`.
TEST(ImageStages, BadParamsAreRefusedWithTheKeyAndReason) {
  const BadParamsCase cases[] = {
      {"convert_unknown_layout", "image.convert", "{to: rgb}", "gray, bgr"},
      {"resize_scale_zero", "image.resize", "{scale: 0}", "greater than 0"},
      {"resize_scale_above_8", "image.resize", "{scale: 9}", "scale"},
      {"resize_scale_and_width", "image.resize", "{scale: 0.5, width: 10}", "not both"},
      {"resize_width_negative", "image.resize", "{width: -1}", "width"},
      {"resize_interpolation", "image.resize", "{interpolation: bicubic}", "cubic"},
      {"canny_aperture_even", "image.canny", "{aperture_size: 4}", "odd"},
      {"canny_aperture_above_7", "image.canny", "{aperture_size: 9}", "aperture_size"},
      {"canny_low_above_high", "image.canny", "{low_threshold: 200, high_threshold: 100}",
       "must not exceed high_threshold"},
      {"canny_negative_threshold", "image.canny", "{low_threshold: -1}", "low_threshold"},
      {"statistics_unknown_key", "image.statistics", "{mode: fast}", "mode"}};
  ScratchDir dir;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string message = error_of([&] { make_stage(stage_yaml(c.stage, c.params), dir.path()); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

}  // namespace
