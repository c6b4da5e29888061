// Checks the stereo matcher tests share (stereo.gc, stereo.ncc, stereo.sgm, its prior): bad parameters refused
// naming the key, and the pair errors every matcher reports naming the frame.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/geometry_types.hpp>
#include <visionpipe/types.hpp>

#include "../stage_test_support.hpp"

namespace vp_stereo_test {

// One frame of a matcher stage through the harness: a copy of its disparity (the packet belongs to
// the plugin) and the stage's metrics after close.
struct Matched {
  visionpipe::Disparity disparity;
  visionpipe::Metrics metrics;
};
// `prior`, `spread`: pushed on stereo.sgm's prior and prior_spread ports when given.
inline std::optional<Matched> run_matcher(const std::string& stage, const std::string& params, const cv::Mat& left,
                                          const cv::Mat& right, const visionpipe::Roi* roi = nullptr,
                                          const visionpipe::Disparity* prior = nullptr,
                                          const visionpipe::Disparity* spread = nullptr) {
  vp_test::ScratchDir dir;
  auto h = vp_test::make_stage("stage: " + stage + "\nparams: {" + params + "}\n", dir.path());
  h.push("left", visionpipe::Image{left, "left"});
  h.push("right", visionpipe::Image{right, "right"});
  if (roi) h.push("roi", *roi);
  if (prior) h.push("prior", *prior);
  if (spread) h.push("prior_spread", *spread);
  h.run_frame();
  auto out = h.outputs_as<visionpipe::Disparity>("disparity");
  EXPECT_EQ(out.size(), 1u);
  if (out.empty()) return std::nullopt;
  Matched m{*out[0], {}};
  m.disparity.values = out[0]->values.clone();
  h.close();
  m.metrics = h.metrics();
  return m;
}

// The right camera of another exposure and response: gain, gamma, black level (as
// image.photometric does, without vignetting), clipped to 8 bits.
inline cv::Mat radiometrically_altered(const cv::Mat& image, double gain, double gamma, double offset) {
  cv::Mat lut(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i)
    lut.at<unsigned char>(i) = cv::saturate_cast<unsigned char>(255.0 * std::pow(gain * i / 255.0, gamma) + offset);
  cv::Mat out;
  cv::LUT(image, lut, out);
  return out;
}

struct RefusedParams {
  std::string params, key, words;  // words: a part of the message ("" = any)
};

// Every case's params make `stage` fail at configuration with a message naming the key.
inline void expect_refused(const std::string& stage, const std::vector<RefusedParams>& cases) {
  vp_test::ScratchDir dir;
  for (const auto& c : cases) {
    const std::string message = vp_test::error_of(
        [&] { vp_test::make_stage("stage: " + stage + "\nparams: {" + c.params + "}\n", dir.path()); });
    EXPECT_NE(message.find(c.key), std::string::npos) << c.params << "\n" << message;
    EXPECT_NE(message.find(c.words), std::string::npos) << c.params << "\n" << message;
  }
}

// `match(params, left, right)` runs one frame: a pair of two sizes and a 16-bit pair are errors
// naming the frame, the sizes and the 8-bit requirement.
template <class Match>
void expect_pair_errors_name_the_frame(Match&& match) {
  const cv::Mat a(40, 60, CV_8UC1, cv::Scalar(1)), b(40, 62, CV_8UC1, cv::Scalar(1));
  std::string message = vp_test::error_of([&] { match("num_disparities: 16", a, b); });
  EXPECT_NE(message.find("frame 0"), std::string::npos) << message;
  EXPECT_NE(message.find("62x40"), std::string::npos) << message;
  const cv::Mat deep(40, 60, CV_16UC1, cv::Scalar(1));
  message = vp_test::error_of([&] { match("num_disparities: 16", deep, deep); });
  EXPECT_NE(message.find("8-bit"), std::string::npos) << message;
}

}  // namespace vp_stereo_test
