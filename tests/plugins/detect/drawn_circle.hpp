// A test image: an antialiased disc with a sub-pixel centre, drawn from its exact area coverage
// (pixels on the edge supersampled 16 x 16), so the true centre is known to ~1e-3 px.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/core.hpp>

namespace vp_test {

inline cv::Mat drawn_disc(cv::Size size, cv::Point2d center, double radius, double inside, double outside,
                          double noise_sigma = 0.0, unsigned seed = 1) {
  cv::Mat image(size, CV_8UC1);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma > 0 ? noise_sigma : 1.0);
  constexpr int kSub = 16;
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const double d = std::hypot(x - center.x, y - center.y);
      double coverage;
      if (d < radius - 1.0) coverage = 1.0;
      else if (d > radius + 1.0) coverage = 0.0;
      else {
        int hits = 0;
        for (int sy = 0; sy < kSub; ++sy)
          for (int sx = 0; sx < kSub; ++sx) {
            // Pixel (x, y) covers [x - 0.5, x + 0.5] x [y - 0.5, y + 0.5].
            const double px = x - 0.5 + (sx + 0.5) / kSub, py = y - 0.5 + (sy + 0.5) / kSub;
            if (std::hypot(px - center.x, py - center.y) <= radius) ++hits;
          }
        coverage = hits / double(kSub * kSub);
      }
      double v = outside + (inside - outside) * coverage;
      if (noise_sigma > 0) v += noise(rng);
      image.at<unsigned char>(y, x) = cv::saturate_cast<unsigned char>(v);
    }
  }
  return image;
}

}  // namespace vp_test
