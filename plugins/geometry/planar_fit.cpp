#include "planar_fit.hpp"

#include <cmath>

namespace visionpipe::geometry {

cv::Vec2d PlanarTransform::apply(const cv::Vec2d& p) const {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * p[0] - s * p[1] + shift[0], s * p[0] + c * p[1] + shift[1]};
}

PlanarTransform fit_planar(const std::deque<cv::Vec2d>& from, const std::deque<cv::Vec2d>& to, bool fit_angle,
                           double angle) {
  cv::Vec2d from_mean(0, 0), to_mean(0, 0);
  for (size_t k = 0; k < from.size(); ++k) {
    from_mean += from[k];
    to_mean += to[k];
  }
  from_mean *= 1.0 / static_cast<double>(from.size());
  to_mean *= 1.0 / static_cast<double>(to.size());
  PlanarTransform out;
  out.angle = angle;
  if (fit_angle) {
    // The angle maximising sum <R a_k, b_k> over centred pairs: atan2(sum a x b, sum a . b).
    double dot = 0, cross = 0;
    for (size_t k = 0; k < from.size(); ++k) {
      const cv::Vec2d a = from[k] - from_mean, b = to[k] - to_mean;
      dot += a[0] * b[0] + a[1] * b[1];
      cross += a[0] * b[1] - a[1] * b[0];
    }
    out.angle = std::atan2(cross, dot);
  }
  const double c = std::cos(out.angle), s = std::sin(out.angle);
  out.shift = to_mean - cv::Vec2d(c * from_mean[0] - s * from_mean[1], s * from_mean[0] + c * from_mean[1]);
  return out;
}

}  // namespace visionpipe::geometry
