// Synthetic samples for the HOG-CN tests and benchmark: an orange disc with a dark rim (a stand-in
// for the paper's spherical robot) on a textured blue-green background, and background-only
// texture. Deterministic from the seed.
#pragma once

#include <cmath>
#include <random>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace vp_hogcn_test {

// Blurred colour noise with a few random line segments: edges in every direction, no disc.
inline cv::Mat textured_background(cv::Size size, unsigned seed) {
  cv::RNG rng(seed);
  cv::Mat small(std::max(1, size.height / 8), std::max(1, size.width / 8), CV_8UC3);
  rng.fill(small, cv::RNG::UNIFORM, cv::Scalar(60, 70, 10), cv::Scalar(170, 150, 70));  // BGR: blue-green
  cv::Mat image;
  cv::resize(small, image, size, 0, 0, cv::INTER_LINEAR);
  cv::Mat noise(size, CV_8UC3);
  rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(12));
  cv::add(image, noise, image);
  const int lines = std::max(2, size.area() / 2000);
  // One draw per statement: a call's arguments are evaluated in an unspecified order (gcc right to
  // left, clang left to right), and one seed must draw one image. The order is gcc's, in which the
  // figures the tests expect were measured.
  for (int i = 0; i < lines; ++i) {
    const int ay = rng.uniform(0, size.height);
    const cv::Point a(rng.uniform(0, size.width), ay);
    const int by = a.y + rng.uniform(-40, 41);
    const cv::Point b(a.x + rng.uniform(-40, 41), by);
    const int thickness = rng.uniform(1, 4);
    const int red = rng.uniform(0, 60);
    const int green = rng.uniform(40, 140);
    cv::line(image, a, b, cv::Scalar(rng.uniform(20, 120), green, red), thickness, cv::LINE_AA);
  }
  return image;
}

// Draws the target: filled orange disc, dark rim, a highlight.
inline void draw_target(cv::Mat& image, cv::Point2d centre, double radius, unsigned seed) {
  cv::RNG rng(seed);
  constexpr int kShift = 4;  // sub-pixel drawing
  const cv::Point c(static_cast<int>(std::lround(centre.x * 16)), static_cast<int>(std::lround(centre.y * 16)));
  const int r = static_cast<int>(std::lround(radius * 16));
  const int red = rng.uniform(220, 256);  // one draw per statement, gcc's order (textured_background)
  const int green = rng.uniform(110, 160);
  const cv::Scalar body(rng.uniform(0, 40), green, red);  // BGR orange
  cv::circle(image, c, r, body, cv::FILLED, cv::LINE_AA, kShift);
  cv::circle(image, c, r, cv::Scalar(20, 30, 60), std::max(2, static_cast<int>(radius / 10)), cv::LINE_AA, kShift);
  cv::circle(image, c - cv::Point(r / 3, r / 3), r / 5, cv::Scalar(200, 230, 255), cv::FILLED, cv::LINE_AA, kShift);
}

// A positive crop: the target filling the crop (radius 0.42..0.5 of the side), slightly off-centre.
inline cv::Mat target_crop(int side, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  cv::Mat image = textured_background({side, side}, seed * 7 + 1);
  const double radius = side * (0.42 + 0.08 * u(random));
  draw_target(image, {side / 2.0 + (u(random) - 0.5) * side * 0.08, side / 2.0 + (u(random) - 0.5) * side * 0.08},
              radius, seed);
  return image;
}

// A frame with one target of the given radius at `centre`, over texture.
inline cv::Mat frame_with_target(cv::Size size, cv::Point2d centre, double radius, unsigned seed) {
  cv::Mat image = textured_background(size, seed);
  draw_target(image, centre, radius, seed + 1);
  return image;
}

}  // namespace vp_hogcn_test
