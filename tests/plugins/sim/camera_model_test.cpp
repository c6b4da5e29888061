// The lens model against OpenCV's: projection equals cv::projectPoints, the Newton inverse equals
// cv::undistortPoints and round-trips to round-off; folded regions are refused. The fisheye
// (equidistant) model against cv::fisheye's the same way, out to 65 deg off axis.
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

// Our projection of each point equals OpenCV's: both evaluate the same polynomial in double, so
// they agree to the round-off of a few hundred pixels.
void expect_projects_as(const CameraModel& m, const std::vector<cv::Point3d>& points,
                        const std::vector<cv::Point2d>& expected) {
  for (size_t i = 0; i < points.size(); ++i) {
    double u = 0, v = 0;
    ASSERT_TRUE(m.project(points[i].x, points[i].y, points[i].z, u, v)) << i;
    EXPECT_NEAR(u, expected[i].x, 1e-9) << i;
    EXPECT_NEAR(v, expected[i].y, 1e-9) << i;
  }
}

TEST(CameraModel, ProjectionMatchesOpenCV) {
  const CameraModel m = lens();
  std::vector<cv::Point3d> points;
  for (double x = -0.8; x <= 0.8; x += 0.2)
    for (double y = -0.6; y <= 0.6; y += 0.2) points.emplace_back(x * 2.5, y * 2.5, 2.5);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix(m), dist_coeffs(m), expected);
  expect_projects_as(m, points, expected);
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

// The panoramic fisheye rig's camera (share/rigs/panoramic_fisheye.yaml): 130 deg across 858 px,
// the TUM VI lens's k1..k4.
CameraModel fisheye_lens() {
  CameraModel m;
  m.fx = m.fy = 377.46;
  m.cx = 428.5;
  m.cy = 199.5;
  m.width = 858;
  m.height = 400;
  m.lens = visionpipe::sim::Lens::kFisheye;
  m.fisheye = {0.0034823894022493434, 0.0007150348452162257, -0.0020532361418706202, 0.00020293673591811182};
  return m;
}

cv::Mat fisheye_coeffs(const CameraModel& m) {
  return (cv::Mat_<double>(1, 4) << m.fisheye.k1, m.fisheye.k2, m.fisheye.k3, m.fisheye.k4);
}

// Rays every 5 deg off axis up to 65 deg (the rig's half field), at eight azimuths.
std::vector<cv::Point3d> rays_to_65_deg() {
  std::vector<cv::Point3d> rays;
  for (int deg = 0; deg <= 65; deg += 5) {
    const double theta = deg * CV_PI / 180;
    for (int k = 0; k < 8; ++k) {
      const double phi = k * CV_PI / 4 + 0.1;
      rays.emplace_back(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    }
  }
  return rays;
}

TEST(CameraModel, FisheyeProjectionMatchesOpenCVTo65Degrees) {
  const CameraModel m = fisheye_lens();
  const std::vector<cv::Point3d> rays = rays_to_65_deg();
  std::vector<cv::Point2d> expected;
  cv::fisheye::projectPoints(rays, expected, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix(m), fisheye_coeffs(m));
  expect_projects_as(m, rays, expected);
  // 65 deg lands on the border: theta_d(65 deg) f = 429 px from the centre (the rig's choice of f).
  double u = 0, v = 0;
  ASSERT_TRUE(m.project(std::sin(65 * CV_PI / 180), 0, std::cos(65 * CV_PI / 180), u, v));
  EXPECT_NEAR(u - m.cx, 429.0, 0.01);
}

TEST(CameraModel, FisheyeRoundTripsTo65Degrees) {
  const CameraModel m = fisheye_lens();
  double worst_pixel = 0, worst_ray = 0;
  for (const cv::Point3d& ray : rays_to_65_deg()) {
    double u = 0, v = 0;
    ASSERT_TRUE(m.project(ray.x, ray.y, ray.z, u, v));
    double x = 0, y = 0;
    ASSERT_TRUE(m.pixel_to_ray(u, v, x, y)) << u << ", " << v;
    worst_ray = std::max({worst_ray, std::abs(x - ray.x / ray.z), std::abs(y - ray.y / ray.z)});
    double u2 = 0, v2 = 0;
    ASSERT_TRUE(m.project(x, y, 1.0, u2, v2));
    worst_pixel = std::max({worst_pixel, std::abs(u2 - u), std::abs(v2 - v)});
  }
  // Newton on theta_d(theta) converges to round-off: at 65 deg, tan theta = 2.14 and a 1e-15
  // error in theta is 5e-15 in x; 1e-12 leaves three orders of room and catches a wrong branch.
  EXPECT_LT(worst_ray, 1e-12);
  EXPECT_LT(worst_pixel, 1e-9) << "ray -> pixel -> ray -> pixel must return to the pixel";
  // Every pixel of the sensor has a ray (the corner is 71.8 deg off axis) and matches OpenCV's
  // inverse, cv::fisheye::undistortPoints with enough iterations.
  std::vector<cv::Point2d> pixels;
  for (int v = 0; v < m.height; v += 25)
    for (int u = 0; u < m.width; u += 33) pixels.emplace_back(u, v);
  pixels.emplace_back(m.width - 1, m.height - 1);
  std::vector<cv::Point2d> reference;
  cv::fisheye::undistortPoints(pixels, reference, camera_matrix(m), fisheye_coeffs(m), cv::noArray(), cv::noArray(),
                               cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-15));
  for (size_t i = 0; i < pixels.size(); ++i) {
    double x = 0, y = 0;
    ASSERT_TRUE(m.pixel_to_ray(pixels[i].x, pixels[i].y, x, y)) << pixels[i];
    EXPECT_NEAR(x, reference[i].x, 1e-9) << pixels[i];
    EXPECT_NEAR(y, reference[i].y, 1e-9) << pixels[i];
  }
}

TEST(CameraModel, FisheyeIsNotAPinholeEvenWithoutDistortion) {
  CameraModel m = fisheye_lens();
  m.fisheye = {};
  EXPECT_TRUE(m.distorted()) << "an ideal equidistant lens still needs the ray table";
  // 45 deg off axis: equidistant radius f pi/4, a pinhole's would be f tan 45 = f.
  double u = 0, v = 0;
  ASSERT_TRUE(m.project(1, 0, 1, u, v));
  EXPECT_NEAR(u - m.cx, m.fx * CV_PI / 4, 1e-9);
}

TEST(CameraModel, FisheyeBeyondItsReachHasNoRay) {
  CameraModel m = fisheye_lens();
  double x = 0, y = 0;
  // 89 deg (kFisheyeMaxAngle) is 586 px off centre at f = 377 px: rays are (x, y, 1), so no ray.
  EXPECT_FALSE(m.pixel_to_ray(m.cx + 600, m.cy, x, y));
  // A strongly negative k1 makes theta_d(theta) turn over (slope 1 + 3 k1 theta^2 = 0 at 0.82 rad
  // for k1 = -0.5): pixels beyond its maximum (0.544 f) have no unique angle.
  m.fisheye = {-0.5, 0, 0, 0};
  EXPECT_TRUE(m.pixel_to_ray(m.cx + 0.4 * m.fx, m.cy, x, y));
  EXPECT_FALSE(m.pixel_to_ray(m.cx + 0.6 * m.fx, m.cy, x, y));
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
