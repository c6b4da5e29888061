// The PFM codec and its one "no value" rule (plugins/common/include/visionpipe/common/pfm.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include <visionpipe/io.hpp>
#include <visionpipe/types.hpp>

#include "../stage_test_support.hpp"
#include "visionpipe/common/pfm.hpp"

namespace {

using visionpipe::Disparity;
using vp_test::error_of;
using vp_test::ScratchDir;
namespace common = visionpipe::common;

constexpr float kInf = std::numeric_limits<float>::infinity();

// The float stored for pixel (x, y) of a little-endian PFM document (rows bottom to top).
float stored(const std::string& doc, int width, int height, int x, int y) {
  const size_t header = doc.size() - static_cast<size_t>(width * height) * sizeof(float);
  float v;
  std::memcpy(&v, doc.data() + header + (static_cast<size_t>((height - 1 - y) * width + x)) * sizeof(float), sizeof v);
  return v;
}

TEST(Pfm, EveryNonFiniteValueIsWrittenAsPlusInfinityAndReadBackAsInvalid) {
  cv::Mat map(2, 3, CV_32FC1, cv::Scalar(1.5f));
  map.at<float>(0, 0) = Disparity::kInvalid;
  map.at<float>(0, 1) = std::numeric_limits<float>::quiet_NaN();
  map.at<float>(1, 2) = kInf;
  map.at<float>(1, 0) = 0.0f;  // a value, not "none"
  const std::string doc = common::encode_pfm(map);
  EXPECT_EQ(doc.rfind("Pf\n3 2\n-1\n", 0), 0u);
  EXPECT_EQ(stored(doc, 3, 2, 0, 0), kInf) << "Middlebury's no-value on disk";
  EXPECT_EQ(stored(doc, 3, 2, 1, 0), kInf);
  EXPECT_EQ(stored(doc, 3, 2, 2, 1), kInf);
  EXPECT_EQ(stored(doc, 3, 2, 0, 1), 0.0f);
  EXPECT_EQ(stored(doc, 3, 2, 2, 0), 1.5f);

  ScratchDir dir;
  common::write_pfm(dir / "m.pfm", map);
  const cv::Mat back = common::read_pfm(dir / "m.pfm");
  ASSERT_EQ(back.size(), map.size());
  EXPECT_EQ(back.at<float>(0, 0), Disparity::kInvalid);
  EXPECT_EQ(back.at<float>(0, 1), Disparity::kInvalid) << "NaN is no value too";
  EXPECT_EQ(back.at<float>(1, 2), Disparity::kInvalid) << "+inf read back is the in-memory invalid";
  EXPECT_EQ(back.at<float>(1, 0), 0.0f);
  EXPECT_EQ(back.at<float>(0, 2), 1.5f);
  // OpenCV's own decoder agrees on the row order.
  const cv::Mat opencv = cv::imread((dir / "m.pfm").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(opencv.size(), map.size());
  EXPECT_EQ(opencv.at<float>(1, 0), 0.0f);
  EXPECT_EQ(opencv.at<float>(0, 2), 1.5f);
}

TEST(Pfm, BigEndianFilesAreRead) {
  // scale > 0: big-endian; one row of two values, 2.0 and +inf (Middlebury's no value).
  std::string doc = "Pf\n2 1\n1\n";
  for (float v : {2.0f, kInf}) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    for (int shift = 24; shift >= 0; shift -= 8) doc.push_back(static_cast<char>((bits >> shift) & 0xff));
  }
  ScratchDir dir;
  visionpipe::write_file_atomically(dir / "be.pfm", doc);
  const cv::Mat map = common::read_pfm(dir / "be.pfm");
  ASSERT_EQ(map.size(), cv::Size(2, 1));
  EXPECT_EQ(map.at<float>(0, 0), 2.0f);
  EXPECT_EQ(map.at<float>(0, 1), Disparity::kInvalid);
}

TEST(Pfm, BadFilesAreNamedInTheError) {
  ScratchDir dir;
  visionpipe::write_file_atomically(dir / "rgb.pfm", "PF\n1 1\n-1\n............");
  visionpipe::write_file_atomically(dir / "short.pfm", "Pf\n4 4\n-1\nabcd");
  visionpipe::write_file_atomically(dir / "text.pfm", "P5\n1 1\n255\n.");
  visionpipe::write_file_atomically(dir / "header.pfm", "Pf\n0 4\n-1\n");
  EXPECT_NE(error_of([&] { common::read_pfm(dir / "rgb.pfm"); }).find("three channels"), std::string::npos);
  const std::string truncated = error_of([&] { common::read_pfm(dir / "short.pfm"); });
  EXPECT_NE(truncated.find("short.pfm"), std::string::npos) << truncated;
  EXPECT_NE(truncated.find("truncated"), std::string::npos) << truncated;
  EXPECT_NE(error_of([&] { common::read_pfm(dir / "text.pfm"); }).find("not a PFM file"), std::string::npos);
  EXPECT_NE(error_of([&] { common::read_pfm(dir / "header.pfm"); }).find("malformed header"), std::string::npos);
  EXPECT_NE(error_of([&] { common::read_pfm(dir / "absent.pfm"); }).find("absent.pfm"), std::string::npos);
  EXPECT_NE(error_of([&] { common::encode_pfm(cv::Mat(1, 1, CV_8UC1)); }).find("CV_32FC1"), std::string::npos);
}

}  // namespace
