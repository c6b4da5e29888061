// A planar rigid transform (an angle and a shift) and its least-squares fit to point pairs
// (2-D Procrustes: centroids, then the angle of the cross-covariance). Used by
// geometry.odometry_fusion; in the geometry maths library so that tests call it directly.
#pragma once

#include <deque>

#include <opencv2/core.hpp>

namespace visionpipe::geometry {

struct PlanarTransform {
  double angle = 0;  // radians, counter-clockwise
  cv::Vec2d shift{0, 0};
  cv::Vec2d apply(const cv::Vec2d& p) const;
};

// The transform that maps `from` onto `to` (same size, not empty) best in least squares; with
// fit_angle false the angle stays `angle` and only the shift is fitted (the centroids').
PlanarTransform fit_planar(const std::deque<cv::Vec2d>& from, const std::deque<cv::Vec2d>& to, bool fit_angle,
                           double angle);

}  // namespace visionpipe::geometry
