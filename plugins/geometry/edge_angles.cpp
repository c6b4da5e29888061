#include "edge_angles.hpp"

#include <cmath>

namespace visionpipe::geometry {

cv::Vec4d refine_segment(const cv::Vec4i& segment, const std::vector<cv::Point>& edge_pixels, double band_px) {
  const cv::Point2d a(segment[0], segment[1]), b(segment[2], segment[3]);
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  if (length <= 0) return {a.x, a.y, b.x, b.y};
  const cv::Point2d along = (b - a) / length, across(-along.y, along.x);
  double n = 0, mx = 0, my = 0;
  std::vector<cv::Point2d> near;
  for (const cv::Point& p : edge_pixels) {
    const cv::Point2d d = cv::Point2d(p) - a;
    const double t = d.dot(along);
    if (std::abs(d.dot(across)) > band_px || t < -band_px || t > length + band_px) continue;
    near.emplace_back(p);
    mx += p.x;
    my += p.y;
    ++n;
  }
  if (n < 3) return {a.x, a.y, b.x, b.y};
  mx /= n;
  my /= n;
  double sxx = 0, syy = 0, sxy = 0;
  for (const cv::Point2d& p : near) {
    sxx += (p.x - mx) * (p.x - mx);
    syy += (p.y - my) * (p.y - my);
    sxy += (p.x - mx) * (p.y - my);
  }
  const double theta = 0.5 * std::atan2(2 * sxy, sxx - syy);  // the principal axis
  const cv::Point2d direction(std::cos(theta), std::sin(theta)), centre(mx, my);
  const auto onto = [&](const cv::Point2d& p) { return centre + direction * (p - centre).dot(direction); };
  const cv::Point2d ra = onto(a), rb = onto(b);
  return {ra.x, ra.y, rb.x, rb.y};
}

double wrap_angle_deg(double a, double period_deg) {
  const double r = std::fmod(a + period_deg / 2, period_deg);
  return (r < 0 ? r + period_deg : r) - period_deg / 2;
}

std::optional<double> dominant_mean_angle(const std::vector<PlaneSegment>& segments, double period_deg,
                                          double tolerance_deg, std::size_t* kept) {
  if (kept) *kept = 0;
  if (segments.empty()) return std::nullopt;
  const auto distance = [&](double a, double b) { return std::abs(wrap_angle_deg(a - b, period_deg)); };
  // The direction with the most length within the tolerance (each segment's own angle a candidate).
  std::size_t best = 0;
  double best_support = -1;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    double support = 0;
    for (const PlaneSegment& s : segments)
      if (distance(s.angle_deg, segments[i].angle_deg) <= tolerance_deg) support += s.length_m;
    if (support > best_support) {
      best_support = support;
      best = i;
    }
  }
  const double scale = 2.0 * M_PI / period_deg;
  double sx = 0, sy = 0;
  std::size_t n = 0;
  for (const PlaneSegment& s : segments) {
    if (distance(s.angle_deg, segments[best].angle_deg) > tolerance_deg) continue;
    sx += s.length_m * std::cos(scale * s.angle_deg);
    sy += s.length_m * std::sin(scale * s.angle_deg);
    ++n;
  }
  if (kept) *kept = n;
  return wrap_angle_deg(std::atan2(sy, sx) / scale, period_deg);
}

}  // namespace visionpipe::geometry
