// The lens model against OpenCV's: projection equals cv::projectPoints, the Newton inverse equals
// cv::undistortPoints and round-trips to round-off; folded regions are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "camera_model.hpp"
#include "detmath.hpp"

namespace {

using visionpipe::sim::CameraModel;

CameraModel lens() {
  CameraModel m;
  m.fx = 820.5;
  m.fy = 818.25;
  m.cx = 331.7;
  m.cy = 242.1;
  m.width = 640;
  m.height = 480;
  m.distortion = {-0.28, 0.09, 0.0012, -0.0007, -0.012};
  return m;
}

cv::Mat camera_matrix(const CameraModel& m) {
  return (cv::Mat_<double>(3, 3) << m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1);
}
cv::Mat dist_coeffs(const CameraModel& m) {
  const auto& d = m.distortion;
  return (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
}

TEST(CameraModel, ProjectionMatchesOpenCV) {
  const CameraModel m = lens();
  std::vector<cv::Point3d> points;
  for (double x = -0.8; x <= 0.8; x += 0.2)
    for (double y = -0.6; y <= 0.6; y += 0.2) points.emplace_back(x * 2.5, y * 2.5, 2.5);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix(m), dist_coeffs(m), expected);
  for (size_t i = 0; i < points.size(); ++i) {
    double u = 0, v = 0;
    ASSERT_TRUE(m.project(points[i].x, points[i].y, points[i].z, u, v));
    EXPECT_NEAR(u, expected[i].x, 1e-9) << i;
    EXPECT_NEAR(v, expected[i].y, 1e-9) << i;
  }
  double u = 0, v = 0;
  EXPECT_FALSE(m.project(0.1, 0.1, -1.0, u, v)) << "points behind the camera do not project";
}

TEST(CameraModel, UndistortMatchesOpenCVAndRoundTrips) {
  const CameraModel m = lens();
  std::vector<cv::Point2d> pixels;
  for (int v = 0; v < m.height; v += 20)
    for (int u = 0; u < m.width; u += 20) pixels.emplace_back(u, v);
  pixels.emplace_back(m.width - 1, m.height - 1);  // the far corner, where distortion is largest
  std::vector<cv::Point2d> reference;
  cv::undistortPoints(pixels, reference, camera_matrix(m), dist_coeffs(m), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-15));
  double worst_roundtrip = 0;
  for (size_t i = 0; i < pixels.size(); ++i) {
    double x = 0, y = 0;
    ASSERT_TRUE(m.pixel_to_ray(pixels[i].x, pixels[i].y, x, y)) << pixels[i];
    // OpenCV's fixed-point iteration converges to the same inverse.
    EXPECT_NEAR(x * m.fx, reference[i].x * m.fx, 1e-4) << pixels[i];
    EXPECT_NEAR(y * m.fy, reference[i].y * m.fy, 1e-4) << pixels[i];
    double u = 0, v = 0;
    ASSERT_TRUE(m.project(x, y, 1.0, u, v));
    worst_roundtrip = std::max({worst_roundtrip, std::abs(u - pixels[i].x), std::abs(v - pixels[i].y)});
  }
  EXPECT_LT(worst_roundtrip, 1e-9) << "pixel -> ray -> pixel must return to the pixel";
}

TEST(CameraModel, DefaultUndistortPointsIsLessAccurateThanNewton) {
  // Why we do not render through cv::undistortPoints' default 5 iterations: at the corner of a
  // strong lens it is visibly off, while Newton is exact to round-off.
  const CameraModel m = lens();
  const std::vector<cv::Point2d> corner{{0.0, 0.0}};
  std::vector<cv::Point2d> five;
  cv::undistortPoints(corner, five, camera_matrix(m), dist_coeffs(m));
  double x = 0, y = 0;
  ASSERT_TRUE(m.pixel_to_ray(0, 0, x, y));
  double u5 = 0, v5 = 0;
  m.project(five[0].x, five[0].y, 1.0, u5, v5);
  EXPECT_GT(std::hypot(u5, v5), 1e-3) << "default undistortPoints round-trips to within " << std::hypot(u5, v5);
}

TEST(CameraModel, FoldedLensRegionHasNoRay) {
  CameraModel m = lens();
  m.distortion = {-0.6, 0, 0, 0, 0};  // r (1 + k1 r^2) peaks at r = 0.745: beyond, no unique inverse
  double x = 0, y = 0;
  EXPECT_TRUE(m.pixel_to_ray(m.cx + 0.2 * m.fx, m.cy, x, y));
  EXPECT_FALSE(m.pixel_to_ray(m.cx + 0.6 * m.fx, m.cy, x, y)) << "beyond the fold's maximum 0.497";
}

TEST(DetMath, AgreesWithStdWithinAFewUlp) {
  namespace det = visionpipe::sim::det;
  for (double x = -20; x <= 20; x += 0.0137) {
    EXPECT_NEAR(det::sin(x), std::sin(x), 4e-16 * std::max(1.0, std::abs(x))) << x;
    EXPECT_NEAR(det::cos(x), std::cos(x), 4e-16 * std::max(1.0, std::abs(x))) << x;
    EXPECT_NEAR(det::exp(x), std::exp(x), 3e-16 * std::exp(x)) << x;
  }
  for (double x = 1e-6; x < 1e6; x *= 1.37) EXPECT_NEAR(det::log(x), std::log(x), 3e-16 * std::max(1.0, std::abs(std::log(x)))) << x;
  // Box-Muller deviates have unit variance.
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double g = det::gaussian(det::hash(42, static_cast<std::uint64_t>(i)));
    sum += g;
    sum2 += g * g;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
}

}  // namespace
