#include "visionpipe/common/undistort_points.hpp"

#include <array>
#include <cmath>

#include <opencv2/calib3d.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::common {
namespace {

std::array<double, 12> coefficients(const std::vector<double>& d) {
  const size_t n = d.size();
  if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    VP_THROW("a distortion vector has 4, 5, 8, 12 or 14 coefficients, not " << n);
  if (n == 14 && (d[12] != 0 || d[13] != 0)) VP_THROW("the tilted sensor model (tau_x, tau_y) is not supported");
  std::array<double, 12> k{};
  for (size_t i = 0; i < std::min<size_t>(n, 12); ++i) k[i] = d[i];
  return k;
}

}  // namespace

cv::Point2d distort_normalized(const cv::Point2d& u, const std::vector<double>& distortion) {
  const std::array<double, 12> k = coefficients(distortion);
  const double x = u.x, y = u.y, r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double radial = (1 + k[0] * r2 + k[1] * r4 + k[4] * r6) / (1 + k[5] * r2 + k[6] * r4 + k[7] * r6);
  return {x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x) + k[8] * r2 + k[9] * r4,
          y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y + k[10] * r2 + k[11] * r4};
}

namespace {

// A fisheye pixel to its normalised ray (x, y) = (X/Z, Y/Z); nullopt when OpenCV's Newton steps do
// not converge (it returns -1e6 then) or the angle is 90 deg or more.
std::optional<cv::Point2d> undistort_fisheye(const cv::Point2d& point, const cv::Matx33d& K,
                                             const std::vector<double>& distortion) {
  if (distortion.size() != 4)
    VP_THROW("a fisheye (equidistant) distortion vector has 4 coefficients k1 k2 k3 k4, not " << distortion.size());
  std::vector<cv::Point2d> in{point}, out;
  cv::fisheye::undistortPoints(in, out, cv::Mat(K), cv::Mat(distortion, true),  cv::noArray(), cv::noArray(),
                               cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 50, 1e-14));
  const cv::Point2d u = out[0];
  if (!std::isfinite(u.x) || !std::isfinite(u.y) || u.x <= -1e5 || u.y <= -1e5) return std::nullopt;
  return u;
}

}  // namespace

std::optional<cv::Point2d> undistort_point(const cv::Point2d& point, const cv::Matx33d& K,
                                           const std::vector<double>& distortion, const cv::Matx33d& R,
                                           const cv::Matx34d& P, LensModel lens) {
  const auto to_view = [&](const cv::Point2d& u) -> std::optional<cv::Point2d> {
    const cv::Vec3d ray = R * cv::Vec3d(u.x, u.y, 1.0);
    if (!(ray[2] > 0)) return std::nullopt;
    const cv::Vec3d p = P.get_minor<3, 3>(0, 0) * ray;
    return cv::Point2d(p[0] / p[2], p[1] / p[2]);
  };
  if (lens == LensModel::kFisheye) {
    const std::optional<cv::Point2d> u = undistort_fisheye(point, K, distortion);
    return u ? to_view(*u) : std::nullopt;
  }
  coefficients(distortion);  // refuses what it cannot model, even for a point needing no step
  const cv::Point2d target((point.x - K(0, 2) - K(0, 1) * (point.y - K(1, 2)) / K(1, 1)) / K(0, 0),
                           (point.y - K(1, 2)) / K(1, 1));
  // Newton from the image centre outwards: the solution for t * target, t = 1/8, 2/8, ..., 1, each
  // starting at the previous one, so that the steps stay on the branch the lens model describes
  // (a fitted model can have other roots beyond the image, where it was not fitted).
  constexpr int kStages = 8;
  constexpr double kStep = 1e-7, kTolerance = 1e-12;
  cv::Point2d u(0, 0);
  for (int stage = 1; stage <= kStages; ++stage) {
    const cv::Point2d goal = target * (static_cast<double>(stage) / kStages);
    const auto residual = [&](const cv::Point2d& v) { return distort_normalized(v, distortion) - goal; };
    cv::Point2d r = residual(u);
    for (int iteration = 0; iteration < 100 && std::hypot(r.x, r.y) > kTolerance; ++iteration) {
      const cv::Point2d dx = (residual(u + cv::Point2d(kStep, 0)) - r) / kStep;
      const cv::Point2d dy = (residual(u + cv::Point2d(0, kStep)) - r) / kStep;
      const double det = dx.x * dy.y - dy.x * dx.y;
      if (!std::isfinite(det) || det == 0) return std::nullopt;
      cv::Point2d step((dy.y * r.x - dy.x * r.y) / det, (-dx.y * r.x + dx.x * r.y) / det);
      // Damped: halve the step until the residual drops (strong distortion overshoots).
      for (int halving = 0;; ++halving) {
        const cv::Point2d next = u - step;
        const cv::Point2d next_r = residual(next);
        if (std::hypot(next_r.x, next_r.y) < std::hypot(r.x, r.y)) {
          u = next;
          r = next_r;
          break;
        }
        if (halving == 30) return std::nullopt;
        step *= 0.5;
      }
    }
    if (!(std::hypot(r.x, r.y) <= 1e-9)) return std::nullopt;
  }
  return to_view(u);
}

std::vector<cv::Point2d> undistort_pixels(const std::vector<cv::Point2d>& pixels, const cv::Mat& K, const cv::Mat& D,
                                          LensModel lens, const cv::Mat& new_K, const std::string& what) {
  std::vector<cv::Point2d> out;
  if (pixels.empty()) return out;
  try {
    if (lens == LensModel::kFisheye)
      cv::fisheye::undistortPoints(pixels, out, K, D, cv::noArray(), new_K);
    else
      cv::undistortPoints(pixels, out, K, D, cv::noArray(), new_K);
  } catch (const cv::Exception& e) {
    VP_THROW("cannot undistort points of " << what << " (" << lens_model_name(lens) << "): " << e.err);
  }
  return out;
}

std::vector<cv::Point2d> project_to_pixels(const std::vector<cv::Point3d>& points, const cv::Mat& K, const cv::Mat& D,
                                           LensModel lens, const std::string& what) {
  std::vector<cv::Point2d> out;
  if (points.empty()) return out;
  try {
    if (lens == LensModel::kFisheye)
      cv::fisheye::projectPoints(points, out, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D);
    else
      cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, out);
  } catch (const cv::Exception& e) {
    VP_THROW("cannot project points into " << what << " (" << lens_model_name(lens) << "): " << e.err);
  }
  return out;
}

void undistort_rectify_map(const cv::Mat& K, const cv::Mat& D, LensModel lens, const cv::Mat& R, const cv::Mat& P,
                           cv::Size size, int map_type, cv::Mat& map1, cv::Mat& map2, const std::string& what) {
  try {
    if (lens == LensModel::kFisheye) {
      const cv::Mat rotation = R.empty() ? cv::Mat::eye(3, 3, CV_64F) : R;
      cv::fisheye::initUndistortRectifyMap(K, D, rotation, P, size, map_type, map1, map2);
    } else {
      cv::initUndistortRectifyMap(K, D, R, P, size, map_type, map1, map2);
    }
  } catch (const cv::Exception& e) {
    VP_THROW("cannot build the undistortion maps of " << what << " (" << lens_model_name(lens) << "): " << e.err);
  }
}

}  // namespace visionpipe::common
