// The Middlebury v2 score the stereo matcher tests share (stereo.ncc, stereo.sgm, stereo.gc).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include <visionpipe/types.hpp>

#include "stereo_test_data.hpp"

namespace vp_stereo_test {

// Middlebury v2 score over the mask pixels (or the known-GT pixels without a mask): the % whose
// disparity is missing or off by more than 1 px, and the % off by more than 1 px among those
// with a disparity (what the left-right check is for), and the density.
struct Score {
  double bad_pct = 0, bad_of_valid_pct = 0, density_pct = 0;
};
inline Score score(const MiddleburyScene& s, const cv::Mat& disparity, const std::string& mask_file) {
  const cv::Mat gt = cv::imread(s.path(s.gt).string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat mask = mask_file.empty() ? cv::Mat() : cv::imread(s.path(mask_file).string(), cv::IMREAD_GRAYSCALE);
  int scored = 0, valid = 0, wrong = 0;
  for (int y = 0; y < gt.rows; ++y)
    for (int x = 0; x < gt.cols; ++x) {
      if (gt.at<std::uint8_t>(y, x) == 0 || (!mask.empty() && mask.at<std::uint8_t>(y, x) != 255)) continue;
      ++scored;
      const float d = disparity.at<float>(y, x);
      if (!visionpipe::Disparity::is_valid(d)) continue;
      ++valid;
      wrong += std::abs(d - gt.at<std::uint8_t>(y, x) / s.gt_scale) > 1.0;
    }
  EXPECT_GT(scored, 1000) << s.name;
  Score out;
  out.bad_pct = 100.0 * (scored - valid + wrong) / std::max(scored, 1);
  out.bad_of_valid_pct = 100.0 * wrong / std::max(valid, 1);
  out.density_pct = 100.0 * valid / std::max(scored, 1);
  return out;
}


// The scene's two views, read with `flags` (grey by default); a test failure when one is missing.
struct ScenePair {
  cv::Mat left, right;
};
inline ScenePair read_pair(const MiddleburyScene& s, int flags = cv::IMREAD_GRAYSCALE) {
  ScenePair p{cv::imread(s.path(s.left).string(), flags), cv::imread(s.path(s.right).string(), flags)};
  EXPECT_FALSE(p.left.empty() || p.right.empty()) << s.path("");
  return p;
}

// The scene of that name (a test failure when there is none).
inline const MiddleburyScene& middlebury_scene(const std::string& name) {
  for (const auto& s : middlebury_scenes())
    if (s.name == name) return s;
  ADD_FAILURE() << "no Middlebury scene " << name;
  return middlebury_scenes()[0];
}

}  // namespace vp_stereo_test
