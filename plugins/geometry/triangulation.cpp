#include "triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/calib3d.hpp>

#include <visionpipe/error.hpp>

namespace visionpipe::geometry {

cv::Point3d triangulate_rectified(const RectifiedPair& pair, cv::Point2d left_px, double disparity) {
  // Without CALIB_ZERO_DISPARITY the principal points differ and a point at infinity has disparity
  // cx1 - cx2, not 0; Q contains the same correction.
  const double d = disparity - (pair.principal_left.x - pair.principal_right_x);
  if (!(d > 0))
    VP_THROW("disparity " << disparity << " px is not in front of the cameras (needs more than "
                          << pair.principal_left.x - pair.principal_right_x << " px)");
  const double x = left_px.x - pair.principal_left.x;
  const double y = left_px.y - pair.principal_left.y;
  return {pair.baseline * x / d, pair.baseline * y / d, pair.baseline * pair.focal_px / d};
}

cv::Matx33d rectified_point_covariance(const RectifiedPair& pair, cv::Point2d left_px, double disparity,
                                       double pixel_sigma, double disparity_sigma) {
  const double d = disparity - (pair.principal_left.x - pair.principal_right_x);
  if (!(d > 0)) VP_THROW("disparity " << disparity << " px is not in front of the cameras");
  const double x = left_px.x - pair.principal_left.x;
  const double y = left_px.y - pair.principal_left.y;
  const double k = pair.baseline / d;
  const cv::Matx33d J(k, 0, -k * x / d, 0, k, -k * y / d, 0, 0, -k * pair.focal_px / d);
  const cv::Matx33d S = cv::Matx33d::diag({pixel_sigma * pixel_sigma, pixel_sigma * pixel_sigma,
                                           disparity_sigma * disparity_sigma});
  return J * S * J.t();
}

cv::Point3d triangulate_with_q(const cv::Matx44d& q, cv::Point2d left_px, double disparity) {
  const cv::Vec4d h = q * cv::Vec4d(left_px.x, left_px.y, disparity, 1.0);
  if (!(std::abs(h[3]) > 0) || !std::isfinite(h[3]))
    VP_THROW("disparity " << disparity << " px reprojects to infinity through Q");
  const cv::Point3d p{h[0] / h[3], h[1] / h[3], h[2] / h[3]};
  if (!(p.z > 0)) VP_THROW("disparity " << disparity << " px reprojects behind the cameras (Z = " << p.z << ")");
  return p;
}

LinearSystem pixel_offset_system(const cv::Matx34d& P1, const cv::Matx34d& P2, cv::Point2d left_px,
                                 cv::Point2d right_px) {
  LinearSystem s;
  // Row pair for one camera: u·(row 3) - (row 1) and v·(row 3) - (row 2), the constant column
  // moved to the right-hand side (eq. 21 for the left camera, eq. 22 for the right).
  const auto rows = [&s](const cv::Matx34d& m, cv::Point2d px, int first_row) {
    for (int k = 0; k < 3; ++k) {
      s.M(first_row, k) = px.x * m(2, k) - m(0, k);
      s.M(first_row + 1, k) = px.y * m(2, k) - m(1, k);
    }
    s.N[first_row] = m(0, 3) - px.x * m(2, 3);
    s.N[first_row + 1] = m(1, 3) - px.y * m(2, 3);
  };
  rows(P1, left_px, 0);
  rows(P2, right_px, 2);
  return s;
}

cv::Point3d solve_least_squares(const LinearSystem& system) {
  const cv::Matx43d& M = system.M;
  const cv::Matx33d MtM = M.t() * M;
  const cv::Vec3d MtN = M.t() * system.N;
  // A relative determinant check: the normal matrix is singular when both rays coincide (same
  // camera centre) or the projection matrices are degenerate.
  const double scale = cv::norm(MtM, cv::NORM_INF);
  const double det = cv::determinant(MtM);
  if (!(scale > 0) || !(std::abs(det) > 1e-12 * scale * scale * scale))
    VP_THROW("least-squares triangulation is singular (MᵀM has determinant " << det
             << "): the two projection matrices do not see the point from two distinct centres");
  const cv::Vec3d X = MtM.inv(cv::DECOMP_CHOLESKY) * MtN;
  return {X[0], X[1], X[2]};
}

cv::Point2d project(const cv::Matx34d& P, const cv::Point3d& X) {
  const cv::Vec3d h = P * cv::Vec4d(X.x, X.y, X.z, 1.0);
  if (!(std::abs(h[2]) > 0)) VP_THROW("point (" << X.x << ", " << X.y << ", " << X.z << ") projects to infinity");
  return {h[0] / h[2], h[1] / h[2]};
}

cv::Point3d triangulate_pixel_offset(const cv::Matx34d& P1, const cv::Matx34d& P2, cv::Point2d left_px,
                                     cv::Point2d right_px, double* residual_px) {
  const cv::Point3d X = solve_least_squares(pixel_offset_system(P1, P2, left_px, right_px));
  if (residual_px) {
    const cv::Point2d e1 = project(P1, X) - left_px;
    const cv::Point2d e2 = project(P2, X) - right_px;
    *residual_px = std::sqrt((e1.dot(e1) + e2.dot(e2)) / 2.0);
  }
  return X;
}

cv::Point2d sphere_image_center(const cv::Matx34d& P, const cv::Point3d& center, double radius) {
  const cv::Vec3d c(center.x, center.y, center.z);
  cv::Matx44d dual;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) dual(i, j) = c[i] * c[j] - (i == j ? radius * radius : 0.0);
    dual(i, 3) = dual(3, i) = c[i];
  }
  dual(3, 3) = 1.0;
  const cv::Matx33d conic = P * dual * P.t();
  if (!(std::abs(conic(2, 2)) > 0))
    VP_THROW("the image of a sphere of radius " << radius << " at (" << center.x << ", " << center.y << ", "
                                                << center.z << ") is not an ellipse (it touches the camera plane)");
  return {conic(0, 2) / conic(2, 2), conic(1, 2) / conic(2, 2)};
}

cv::Point3d triangulate_sphere_center(const cv::Matx34d& P1, const cv::Matx34d& P2, cv::Point2d left_px,
                                      cv::Point2d right_px, double radius, double* residual_px) {
  cv::Point3d X = solve_least_squares(pixel_offset_system(P1, P2, left_px, right_px));
  cv::Point2d shift_left(0, 0), shift_right(0, 0);
  for (int round = 0; round < 10; ++round) {
    shift_left = project(P1, X) - sphere_image_center(P1, X, radius);
    shift_right = project(P2, X) - sphere_image_center(P2, X, radius);
    const cv::Point3d next =
        solve_least_squares(pixel_offset_system(P1, P2, left_px + shift_left, right_px + shift_right));
    const double step = cv::norm(next - X);
    X = next;
    if (step < 1e-12) break;
  }
  if (residual_px) {
    const cv::Point2d e1 = project(P1, X) - (left_px + shift_left);
    const cv::Point2d e2 = project(P2, X) - (right_px + shift_right);
    *residual_px = std::sqrt((e1.dot(e1) + e2.dot(e2)) / 2.0);
  }
  return X;
}

cv::Point3d triangulate_general(double fa, cv::Point2d left, double fb, cv::Point2d right,
                                const cv::Matx33d& R, const cv::Vec3d& T, GeneralEquation equation) {
  if (!(fa > 0) || !(fb > 0)) VP_THROW("focal lengths must be positive, got " << fa << " and " << fb);
  // A_j = N_j1·xa + N_j2·ya + N_j3·fa: row j of R applied to the left ray (xa, ya, fa).
  const auto a = [&](int j) { return R(j, 0) * left.x + R(j, 1) * left.y + R(j, 2) * fa; };
  // Eq. 11: Z = fa (fb Gx - xb Gz) / (xb A3 - fb A1); its y twin uses the second row.
  const double denominator_x = right.x * a(2) - fb * a(0);
  const double denominator_y = right.y * a(2) - fb * a(1);
  bool use_x = true;
  switch (equation) {
    case GeneralEquation::kHorizontal: use_x = true; break;
    case GeneralEquation::kVertical: use_x = false; break;
    case GeneralEquation::kBestConditioned: use_x = std::abs(denominator_x) >= std::abs(denominator_y); break;
  }
  const double denominator = use_x ? denominator_x : denominator_y;
  const double numerator = use_x ? fa * (fb * T[0] - right.x * T[2]) : fa * (fb * T[1] - right.y * T[2]);
  // Relative to the size of its terms: a vanishing denominator means the rays are parallel in that
  // direction (e.g. the x form with a purely vertical baseline).
  const double term_scale = std::abs(right.x * a(2)) + std::abs(fb * a(0)) + std::abs(right.y * a(2)) +
                            std::abs(fb * a(1));
  if (!(std::abs(denominator) > 1e-12 * term_scale))
    VP_THROW("the " << (use_x ? "horizontal" : "vertical")
                    << " closed form is degenerate for this pair (denominator " << denominator
                    << "): the baseline has no component along that image axis; use the other equation");
  const double Z = numerator / denominator;
  return {Z * left.x / fa, Z * left.y / fa, Z};
}

cv::Point2d normalise_pixel(const cv::Matx33d& K, const std::vector<double>& D, cv::Point2d pixel,
                            LensModel lens) {
  cv::Point2d normalised;
  const bool distorted = std::any_of(D.begin(), D.end(), [](double k) { return k != 0.0; });
  if (lens == LensModel::kFisheye) {
    if (D.size() != 4) VP_THROW("a fisheye (equidistant) distortion has 4 coefficients k1..k4, not " << D.size());
    std::vector<cv::Point2d> in{pixel}, out;
    cv::fisheye::undistortPoints(in, out, cv::Mat(K), cv::Mat(D));
    normalised = out[0];
  } else if (distorted) {
    std::vector<cv::Point2d> in{pixel}, out;
    cv::undistortPoints(in, out, cv::Mat(K), cv::Mat(D));
    normalised = out[0];
  } else {
    // Inverse of K for an upper-triangular K with skew K(0,1).
    normalised.y = (pixel.y - K(1, 2)) / K(1, 1);
    normalised.x = (pixel.x - K(0, 2) - K(0, 1) * normalised.y) / K(0, 0);
  }
  return {K(0, 0) * normalised.x, K(0, 0) * normalised.y};
}

Statistic parse_statistic(const std::string& name) {
  if (name == "median") return Statistic::kMedian;
  if (name == "mean") return Statistic::kMean;
  if (name == "trimmed_mean") return Statistic::kTrimmedMean;
  VP_THROW("unknown statistic '" << name << "' (expected median, mean or trimmed_mean)");
}

double robust_statistic(std::vector<float>& values, Statistic statistic, double trim_fraction) {
  if (values.empty()) VP_THROW("robust statistic of an empty set of values");
  const size_t n = values.size();
  switch (statistic) {
    case Statistic::kMean:
      return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(n);
    case Statistic::kMedian: {
      const auto middle = values.begin() + static_cast<std::ptrdiff_t>(n / 2);
      std::nth_element(values.begin(), middle, values.end());
      if (n % 2 == 1) return *middle;
      // The lower middle value is the largest of the lower half.
      const float lower = *std::max_element(values.begin(), middle);
      return (static_cast<double>(lower) + *middle) / 2.0;
    }
    case Statistic::kTrimmedMean: {
      if (!(trim_fraction >= 0.0 && trim_fraction < 0.5))
        VP_THROW("trim fraction must be in [0, 0.5), got " << trim_fraction);
      std::sort(values.begin(), values.end());
      size_t cut = static_cast<size_t>(std::floor(trim_fraction * static_cast<double>(n)));
      if (2 * cut >= n) cut = (n - 1) / 2;
      const auto first = values.begin() + static_cast<std::ptrdiff_t>(cut);
      const auto last = values.end() - static_cast<std::ptrdiff_t>(cut);
      return std::accumulate(first, last, 0.0) / static_cast<double>(last - first);
    }
  }
  VP_THROW("unknown statistic");
}

}  // namespace visionpipe::geometry
