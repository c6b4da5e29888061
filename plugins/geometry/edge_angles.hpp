// The mean direction of an object's straight edges on a plane (geometry.object_angle's maths, a
// library function so that tests call it directly).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

namespace visionpipe::geometry {

// A segment on the plane: its direction angle (deg, about the plane's normal) and its length (m).
struct PlaneSegment {
  double angle_deg = 0;
  double length_m = 0;
};

// A Hough segment (x0, y0, x1, y1) refitted to the edge pixels within band_px of it and between its
// ends (total least squares: the pixels' principal axis), its end points moved onto that line. The
// probabilistic Hough transform walks its segments along its quantised angle (hough_theta_deg), so
// their end points carry up to half a step of angle error; the fit removes it. Fewer than three
// pixels: the segment as it was.
cv::Vec4d refine_segment(const cv::Vec4i& segment, const std::vector<cv::Point>& edge_pixels, double band_px);

// a mod period, in [-period/2, period/2).
double wrap_angle_deg(double a, double period_deg);

// The dominant family's mean angle mod period (deg, in [-period/2, period/2)): the family is the
// segment direction with the most length within tolerance_deg; its segments are averaged by a
// length-weighted circular mean on the circle of one period (2 pi a / period). `kept` receives how
// many segments it averaged. nullopt for no segments.
std::optional<double> dominant_mean_angle(const std::vector<PlaneSegment>& segments, double period_deg,
                                          double tolerance_deg, std::size_t* kept = nullptr);

}  // namespace visionpipe::geometry
