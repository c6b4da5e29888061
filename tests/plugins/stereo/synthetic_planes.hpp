// A synthetic rectified pair with exact ground truth for the matcher tests (stereo.gc, stereo.sgm,
// the disparity filters): two fronto-parallel textured planes, and the bad-pixel score against it.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/types.hpp>

namespace vp_stereo_test {

using visionpipe::Disparity;

// A rectified pair of two fronto-parallel textured planes: a background at disparity `back` and a
// rectangle in front at `front`, each plane with its own random texture (blurred a little so that
// neighbouring pixels correlate, as in a real image). x_right = x_left - d, as in Middlebury.
struct SyntheticPair {
  cv::Mat left, right;              // 8-bit gray
  cv::Mat left_truth, right_truth;  // CV_32F disparity of every pixel of each view
};

inline SyntheticPair render_planes(cv::Size size, cv::Rect front_rect, int back, int front, unsigned seed,
                            double noise_sigma = 0) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> grey(0, 255);
  auto texture = [&] {
    cv::Mat t(size.height, size.width + 64, CV_8UC1);
    for (int y = 0; y < t.rows; ++y)
      for (int x = 0; x < t.cols; ++x) t.at<unsigned char>(y, x) = static_cast<unsigned char>(grey(rng));
    cv::GaussianBlur(t, t, cv::Size(3, 3), 0.8);
    return t;
  };
  const cv::Mat back_texture = texture(), front_texture = texture();
  SyntheticPair p;
  p.left.create(size, CV_8UC1);
  p.right.create(size, CV_8UC1);
  p.left_truth.create(size, CV_32FC1);
  p.right_truth.create(size, CV_32FC1);
  // Texture coordinates are those of the left view (+32 so the right view never reads outside).
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const bool left_front = front_rect.contains({x, y});
      p.left.at<unsigned char>(y, x) = (left_front ? front_texture : back_texture).at<unsigned char>(y, x + 32);
      p.left_truth.at<float>(y, x) = static_cast<float>(left_front ? front : back);
      const bool right_front = front_rect.contains({x + front, y});
      p.right.at<unsigned char>(y, x) = right_front ? front_texture.at<unsigned char>(y, x + front + 32)
                                                    : back_texture.at<unsigned char>(y, x + back + 32);
      p.right_truth.at<float>(y, x) = static_cast<float>(right_front ? front : back);
    }
  if (noise_sigma > 0) {
    for (cv::Mat* img : {&p.left, &p.right}) {
      cv::Mat noise(size, CV_16SC1);
      cv::RNG noise_rng(seed + (img == &p.left ? 0 : 1000));  // not cv::theRNG(): independent of test order
      noise_rng.fill(noise, cv::RNG::NORMAL, 0, noise_sigma);
      cv::Mat sum;
      img->convertTo(sum, CV_16SC1);
      sum += noise;
      sum.convertTo(*img, CV_8UC1);
    }
  }
  return p;
}

// Percentage of pixels with an error above 1 px (invalid = bad), counted where the truth is
// visible in the other view (the other view's truth at the matching pixel agrees) and the match
// lies inside the image; `other_sign` = -1 for the left view (x_r = x_l - d), +1 for the right.
inline double bad_percent(const cv::Mat& disparity, const cv::Mat& truth, const cv::Mat& other_truth, int other_sign) {
  int counted = 0, bad = 0;
  for (int y = 0; y < truth.rows; ++y)
    for (int x = 0; x < truth.cols; ++x) {
      const float d = truth.at<float>(y, x);
      const int xo = x + other_sign * static_cast<int>(d);
      if (xo < 0 || xo >= truth.cols || other_truth.at<float>(y, xo) != d) continue;
      ++counted;
      const float v = disparity.at<float>(y, x);
      bad += !Disparity::is_valid(v) || std::abs(v - d) > 1.0f;
    }
  EXPECT_GT(counted, truth.total() / 2);
  return 100.0 * bad / std::max(counted, 1);
}

}  // namespace vp_stereo_test
