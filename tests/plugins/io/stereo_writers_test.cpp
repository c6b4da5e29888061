// io.disparity_writer and io.points_writer: files that other tools read back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include <visionpipe/geometry_types.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Disparity;

// A 5x4 map with a ramp, one invalid pixel and a row-dependent offset (so flipped rows show).
Disparity ramp_disparity() {
  Disparity d;
  d.values.create(4, 5, CV_32FC1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) d.values.at<float>(y, x) = 2.0f + 0.25f * static_cast<float>(x) + 3.0f * static_cast<float>(y);
  d.values.at<float>(1, 2) = Disparity::kInvalid;
  d.min_disparity = 0;
  d.num_disparities = 16;
  d.camera = "left";
  return d;
}

TEST(DisparityWriter, PfmIsReadBackByOpenCvsOwnDecoderWithRowsInPlace) {
  ScratchDir dir;
  auto h = make_stage("stage: io.disparity_writer\nparams: {directory: out, format: both}\n", dir.path());
  const Disparity d = ramp_disparity();
  h.push("disparity", d);
  h.run_frame();
  h.push("disparity", d);
  h.run_frame();
  h.close();
  EXPECT_EQ(entries(dir / "out"), (std::vector<std::string>{"disparity_000000.pfm", "disparity_000000.png",
                                                              "disparity_000001.pfm", "disparity_000001.png"}));
  const std::string bytes = read_text(dir / "out" / "disparity_000000.pfm");
  EXPECT_EQ(bytes.substr(0, 9), "Pf\n5 4\n-1") << "one channel, little-endian";
  // Middlebury stores rows bottom to top: the first stored float is the bottom-left pixel.
  float first;
  std::memcpy(&first, bytes.data() + bytes.size() - 4 * 5 * 4, sizeof first);
  EXPECT_EQ(first, d.values.at<float>(3, 0));
  const cv::Mat back = cv::imread((dir / "out" / "disparity_000000.pfm").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_32FC1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) {
      if (y == 1 && x == 2)
        EXPECT_TRUE(std::isinf(back.at<float>(y, x)) && back.at<float>(y, x) > 0) << "invalid = +inf";
      else
        EXPECT_EQ(back.at<float>(y, x), d.values.at<float>(y, x)) << x << "," << y;
    }
  const cv::Mat png = cv::imread((dir / "out" / "disparity_000000.png").string(), cv::IMREAD_COLOR);
  ASSERT_EQ(png.size(), d.values.size());
  EXPECT_EQ(png.at<cv::Vec3b>(1, 2), cv::Vec3b(0, 0, 0)) << "invalid pixels are black";
  EXPECT_NE(png.at<cv::Vec3b>(0, 0), png.at<cv::Vec3b>(3, 4)) << "different disparities, different colours";
  EXPECT_EQ(h.metrics().values.at("files_written_count"), 4);
}

TEST(DisparityWriter, FilenameWithoutIndexIsRefused) {
  ScratchDir dir;
  const std::string message =
      error_of([&] { make_stage("stage: io.disparity_writer\nparams: {filename: disparity}\n", dir.path()); });
  EXPECT_NE(message.find("filename"), std::string::npos) << message;
  EXPECT_NE(message.find("{index}"), std::string::npos) << message;
}

TEST(PointsWriter, PlyPointsEqualReprojectImageTo3D) {
  ScratchDir dir;
  visionpipe::StereoGeometry g;
  const double f = 500, B = 0.1, cx = 2, cy = 1.5;
  g.Q = cv::Matx44d(1, 0, 0, -cx, 0, 1, 0, -cy, 0, 0, 0, f, 0, 0, 1 / B, 0);
  const Disparity d = ramp_disparity();
  cv::Mat colors(4, 5, CV_8UC3, cv::Scalar(10, 20, 30));
  auto h = make_stage("stage: io.points_writer\nparams: {format: ascii}\n", dir.path());
  h.push("disparity", d);
  h.push("geometry", g);
  h.push("image", visionpipe::Image{colors, "left"});
  h.run_frame();
  h.close();
  const std::string text = read_text(dir / "points_000000.ply");
  ASSERT_NE(text.find("element vertex 19\n"), std::string::npos) << "20 pixels, one invalid\n" << text;
  std::istringstream in(text.substr(text.find("end_header\n") + 11));
  cv::Mat expected;
  cv::reprojectImageTo3D(d.values, expected, cv::Mat(g.Q));
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) {
      if (y == 1 && x == 2) continue;
      float X, Y, Z;
      int r, gr, b;
      ASSERT_TRUE(in >> X >> Y >> Z >> r >> gr >> b);
      const cv::Vec3f e = expected.at<cv::Vec3f>(y, x);
      EXPECT_NEAR(X, e[0], 1e-5);
      EXPECT_NEAR(Y, e[1], 1e-5);
      EXPECT_NEAR(Z, e[2], 1e-4);
      EXPECT_EQ(r, 30) << "BGR image, RGB in PLY";
      EXPECT_EQ(b, 10);
    }
  EXPECT_EQ(h.metrics().values.at("points_written_count"), 19);
}

TEST(PointsWriter, BinaryPlyAndMaxDepthAndMissingQ) {
  ScratchDir dir;
  const Disparity d = ramp_disparity();
  // Q with f*B = 50 (f = 500 px, B = 0.1 m): Z = 50 / d; max_depth 10 m keeps d >= 5.
  std::string q = "[1, 0, 0, -2, 0, 1, 0, -1.5, 0, 0, 0, 500, 0, 0, 10, 0]";
  auto h = make_stage("stage: io.points_writer\nparams: {max_depth: 10, q: " + q + "}\n", dir.path());
  h.push("disparity", d);
  h.run_frame();
  h.close();
  int kept = 0;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) kept += Disparity::is_valid(d.values.at<float>(y, x)) && d.values.at<float>(y, x) >= 5;
  const std::string bytes = read_text(dir / "points_000000.ply");
  EXPECT_NE(bytes.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(bytes.find("element vertex " + std::to_string(kept) + "\n"), std::string::npos);
  EXPECT_EQ(bytes.size() - (bytes.find("end_header\n") + 11), static_cast<size_t>(kept) * 15) << "3 floats + 3 bytes";

  auto no_q = make_stage("stage: io.points_writer\nparams: {}\n", dir.path());
  no_q.push("disparity", d);
  const std::string message = error_of([&] { no_q.run_frame(); });
  EXPECT_NE(message.find("frame 0"), std::string::npos) << message;
  EXPECT_NE(message.find("geometry"), std::string::npos) << message;
  const std::string bad_q =
      error_of([&] { make_stage("stage: io.points_writer\nparams: {q: [1, 2, 3]}\n", dir.path()); });
  EXPECT_NE(bad_q.find("16 values"), std::string::npos) << bad_q;
}

}  // namespace
