#include "camera_model.hpp"

#include <cmath>

namespace visionpipe::sim {

namespace {

// theta_d(theta) / theta and its derivative d theta_d / d theta (cv::fisheye's polynomial).
double fisheye_scale(const FisheyeDistortion& k, double t2) {
  return 1.0 + t2 * (k.k1 + t2 * (k.k2 + t2 * (k.k3 + t2 * k.k4)));
}
double fisheye_slope(const FisheyeDistortion& k, double t2) {
  return 1.0 + t2 * (3.0 * k.k1 + t2 * (5.0 * k.k2 + t2 * (7.0 * k.k3 + t2 * 9.0 * k.k4)));
}

}  // namespace

bool CameraModel::fisheye_angle(double theta_d, double& theta) const {
  if (!(theta_d >= 0.0) || !std::isfinite(theta_d)) return false;
  theta = theta_d;  // the equidistant guess: exact for k = 0
  bool converged = false;
  for (int it = 0; it < 30; ++it) {
    const double t2 = theta * theta;
    const double slope = fisheye_slope(fisheye, t2);
    if (!(slope > 0.0)) return false;  // theta_d stopped increasing: no unique inverse
    const double step = (theta * fisheye_scale(fisheye, t2) - theta_d) / slope;
    theta -= step;
    if (!std::isfinite(theta) || theta < 0.0) return false;
    if (std::abs(step) <= 1e-15 * (1.0 + theta)) {
      converged = true;
      break;
    }
  }
  const double t2 = theta * theta;
  const double residual = std::abs(theta * fisheye_scale(fisheye, t2) - theta_d);
  if (!converged && residual > 1e-13 * (1.0 + theta_d)) return false;
  return theta < kFisheyeMaxAngle && fisheye_slope(fisheye, t2) > 0.0;
}

void CameraModel::distort(double x, double y, double& xd, double& yd) const {
  if (lens == Lens::kFisheye) {
    const double r = std::hypot(x, y);
    if (r == 0.0) {
      xd = yd = 0.0;
      return;
    }
    const double theta = std::atan(r);
    const double scale = theta * fisheye_scale(fisheye, theta * theta) / r;
    xd = x * scale;
    yd = y * scale;
    return;
  }
  const Distortion& d = distortion;
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  xd = x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x);
  yd = y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y;
}

bool CameraModel::undistort(double xd, double yd, double& x, double& y) const {
  if (lens == Lens::kFisheye) {
    const double theta_d = std::hypot(xd, yd);
    double theta = 0;
    if (!fisheye_angle(theta_d, theta)) return false;
    if (theta_d == 0.0) {
      x = y = 0.0;
      return true;
    }
    const double scale = std::tan(theta) / theta_d;
    x = xd * scale;
    y = yd * scale;
    return true;
  }
  const Distortion& d = distortion;
  if (!d.any()) {
    x = xd;
    y = yd;
    return true;
  }
  constexpr int kMaxIterations = 30;
  constexpr double kTolerance = 1e-15;
  bool converged = false;
  for (int it = 0; it < kMaxIterations; ++it) {
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
    const double dradial = d.k1 + r2 * (2.0 * d.k2 + 3.0 * d.k3 * r2);  // d radial / d r2
    const double fx_ = x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x) - xd;
    const double fy_ = y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y - yd;
    // Jacobian of the distortion map.
    const double j00 = radial + 2.0 * x * x * dradial + 2.0 * d.p1 * y + 6.0 * d.p2 * x;
    const double j01 = 2.0 * x * y * dradial + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    const double j10 = 2.0 * x * y * dradial + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    const double j11 = radial + 2.0 * y * y * dradial + 6.0 * d.p1 * y + 2.0 * d.p2 * x;
    const double det = j00 * j11 - j01 * j10;
    if (!(det > 0.0)) return false;  // fold of the distortion map: no unique inverse here
    const double dx = (j11 * fx_ - j01 * fy_) / det;
    const double dy = (j00 * fy_ - j10 * fx_) / det;
    x -= dx;
    y -= dy;
    if (std::abs(dx) + std::abs(dy) <= kTolerance * (1.0 + std::abs(x) + std::abs(y))) {
      converged = true;
      break;
    }
  }
  if (!std::isfinite(x) || !std::isfinite(y)) return false;
  // Accept the last iterate when the residual is at round-off level even if the step test was not
  // met (Newton may oscillate in the last bit).
  double cx_ = 0, cy_ = 0;
  distort(x, y, cx_, cy_);
  const double residual = std::abs(cx_ - xd) + std::abs(cy_ - yd);
  if (!converged && residual > 1e-12 * (1.0 + std::abs(xd) + std::abs(yd))) return false;
  // Ambiguity check: the radial profile r*radial(r) must still be increasing at the solution,
  // otherwise Newton found the outer branch of a folded lens model.
  const double r2 = x * x + y * y;
  const double slope = 1.0 + r2 * (3.0 * d.k1 + r2 * (5.0 * d.k2 + 7.0 * d.k3 * r2));
  return slope > 0.0;
}

bool CameraModel::project(double X, double Y, double Z, double& u, double& v) const {
  if (!(Z > 0.0)) return false;
  double xd = 0, yd = 0;
  distort(X / Z, Y / Z, xd, yd);
  u = fx * xd + cx;
  v = fy * yd + cy;
  return true;
}

bool CameraModel::pixel_to_ray(double u, double v, double& x, double& y) const {
  const double xd = (u - cx) / fx, yd = (v - cy) / fy;
  x = xd;
  y = yd;
  return undistort(xd, yd, x, y);
}

}  // namespace visionpipe::sim
