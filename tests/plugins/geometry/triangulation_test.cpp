// The triangulation maths on exact synthetic correspondences: known 3-D points projected with
// known cameras must come back to within rounding (~1e-9 m for points about a metre away: double
// precision carries ~16 digits, the pixel coordinates lose about six of them to the f·B scale).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/error.hpp>

#include "triangulation.hpp"

namespace vg = visionpipe::geometry;

namespace {

constexpr double kFocal = 3478.26;  // the static-target paper's rig: 12 mm lens, 3.45 um pixels
constexpr double kBaseline = 0.1;
constexpr double kExact = 1e-9;     // metres

cv::Matx34d rectified_left(double cx, double cy) { return {kFocal, 0, cx, 0, 0, kFocal, cy, 0, 0, 0, 1, 0}; }
cv::Matx34d rectified_right(double cx, double cy) {
  return {kFocal, 0, cx, -kFocal * kBaseline, 0, kFocal, cy, 0, 0, 0, 1, 0};
}

std::vector<cv::Point3d> test_points() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-0.3, 0.3), z(0.4, 2.0);
  std::vector<cv::Point3d> points{{-0.005, 0.042, 0.7}, {0, 0, 0.7}, {0.15125, 0, 0.7}};
  for (int i = 0; i < 50; ++i) points.push_back({xy(rng), xy(rng), z(rng)});
  return points;
}

double distance(const cv::Point3d& a, const cv::Point3d& b) { return cv::norm(a - b); }

}  // namespace

TEST(PixelOffsetSystem, RowsAreThePapersEquations) {
  const cv::Matx34d P1(1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12);
  const cv::Matx34d P2(13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24);
  const cv::Point2d x1(100.5, 200.25), x2(50.75, 199.5);
  const vg::LinearSystem s = vg::pixel_offset_system(P1, P2, x1, x2);
  // Written out element by element, as eqs. 21-22 do (m_jk: row j, column k, 1-based).
  const auto m1 = [&](int j, int k) { return P1(j - 1, k - 1); };
  const auto m2 = [&](int j, int k) { return P2(j - 1, k - 1); };
  for (int k = 1; k <= 3; ++k) {
    EXPECT_DOUBLE_EQ(s.M(0, k - 1), x1.x * m1(3, k) - m1(1, k));
    EXPECT_DOUBLE_EQ(s.M(1, k - 1), x1.y * m1(3, k) - m1(2, k));
    EXPECT_DOUBLE_EQ(s.M(2, k - 1), x2.x * m2(3, k) - m2(1, k));
    EXPECT_DOUBLE_EQ(s.M(3, k - 1), x2.y * m2(3, k) - m2(2, k));
  }
  EXPECT_DOUBLE_EQ(s.N[0], m1(1, 4) - x1.x * m1(3, 4));
  EXPECT_DOUBLE_EQ(s.N[1], m1(2, 4) - x1.y * m1(3, 4));
  EXPECT_DOUBLE_EQ(s.N[2], m2(1, 4) - x2.x * m2(3, 4));
  EXPECT_DOUBLE_EQ(s.N[3], m2(2, 4) - x2.y * m2(3, 4));
}

TEST(PixelOffset, ExactCorrespondencesOnARectifiedPair) {
  const cv::Matx34d P1 = rectified_left(1223.5, 1023.5), P2 = rectified_right(1223.5, 1023.5);
  for (const cv::Point3d& X : test_points()) {
    double residual = -1;
    const cv::Point3d got = vg::triangulate_pixel_offset(P1, P2, vg::project(P1, X), vg::project(P2, X), &residual);
    EXPECT_LT(distance(got, X), kExact) << X;
    EXPECT_LT(residual, 1e-6);
  }
}

TEST(PixelOffset, ExactCorrespondencesOnAGeneralPair) {
  // Different intrinsics, a rotated and shifted right camera: the least squares does not need a
  // rectified pair.
  const cv::Matx33d K1(3400, 0.5, 1200, 0, 3420, 1010, 0, 0, 1), K2(3500, 0, 1250, 0, 3490, 1030, 0, 0, 1);
  cv::Matx33d R;
  cv::Rodrigues(cv::Vec3d(0.02, -0.05, 0.01), R);
  const cv::Vec3d T(-0.1, 0.004, 0.01);
  cv::Matx34d Rt1 = cv::Matx34d::eye(), Rt2;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Rt2(r, c) = R(r, c);
    Rt2(r, 3) = T[r];
  }
  const cv::Matx34d P1 = K1 * Rt1, P2 = K2 * Rt2;
  for (const cv::Point3d& X : test_points()) {
    const cv::Point3d got = vg::triangulate_pixel_offset(P1, P2, vg::project(P1, X), vg::project(P2, X));
    EXPECT_LT(distance(got, X), kExact) << X;
  }
}

TEST(PixelOffset, NoisyCentresGiveTheLeastSquaresPointAndAResidual) {
  const cv::Matx34d P1 = rectified_left(1223.5, 1023.5), P2 = rectified_right(1223.5, 1023.5);
  const cv::Point3d X(0.02, 0.01, 0.7);
  // Rows that disagree by one pixel: no exact solution. The point lies between the two rays (its
  // row halfway, so Y as before); the least squares is algebraic, not geometric, so X and Z move
  // by micrometres; the RMS reprojection error reports the disagreement (0.5 px in each image).
  double residual = 0;
  const cv::Point3d got = vg::triangulate_pixel_offset(P1, P2, vg::project(P1, X) + cv::Point2d(0, 0.5),
                                                       vg::project(P2, X) - cv::Point2d(0, 0.5), &residual);
  EXPECT_NEAR(got.y, X.y, 1e-6);
  EXPECT_NEAR(got.z, X.z, 1e-5);
  EXPECT_NEAR(got.x, X.x, 1e-5);
  EXPECT_NEAR(residual, 0.5, 1e-3);
}

TEST(PixelOffset, SameCameraTwiceIsSingular) {
  const cv::Matx34d P = rectified_left(1223.5, 1023.5);
  const cv::Point2d x(1300, 1000);
  EXPECT_THROW(vg::triangulate_pixel_offset(P, P, x, x), visionpipe::Error);
}

namespace {

// Centre of the image of a sphere, independently of sphere_image_center: the silhouette is the
// circle of tangency on the sphere (centre c + (o - c)·r²/|o - c|², radius r·sqrt(1 - r²/|o - c|²),
// in the plane normal to o - c, o the camera centre); project 720 of its points and fit an ellipse.
cv::Point2d silhouette_center(const cv::Matx34d& P, const cv::Point3d& c, double r) {
  cv::Mat camera_center;
  cv::SVD::solveZ(cv::Mat(P), camera_center);  // P·o = 0
  const cv::Point3d o(camera_center.at<double>(0) / camera_center.at<double>(3),
                      camera_center.at<double>(1) / camera_center.at<double>(3),
                      camera_center.at<double>(2) / camera_center.at<double>(3));
  const cv::Vec3d axis = cv::normalize(cv::Vec3d(o.x - c.x, o.y - c.y, o.z - c.z));
  const double distance2 = cv::norm(o - c) * cv::norm(o - c);
  const cv::Point3d ring_center = c + (o - c) * (r * r / distance2);
  const double ring_radius = r * std::sqrt(1 - r * r / distance2);
  const cv::Vec3d u = cv::normalize(axis.cross(cv::Vec3d(0, 1, 0))), v = axis.cross(u);
  std::vector<cv::Point2f> image;
  for (int k = 0; k < 720; ++k) {
    const double t = 2 * CV_PI * k / 720;
    const cv::Vec3d p = cv::Vec3d(ring_center.x, ring_center.y, ring_center.z) +
                        ring_radius * (std::cos(t) * u + std::sin(t) * v);
    const cv::Point2d x = vg::project(P, {p[0], p[1], p[2]});
    image.emplace_back(static_cast<float>(x.x), static_cast<float>(x.y));
  }
  return cv::fitEllipseDirect(image).center;
}

}  // namespace

TEST(SphereImage, CentreOfTheEllipseMatchesTheSilhouette) {
  const cv::Matx34d P1 = rectified_left(1223.5, 1023.5);
  // On the axis of P = K[I|0] with x = X·Z / (Z² - r²): the closed form of the header.
  const cv::Point3d c(0.15125, -0.03, 0.7);
  const cv::Point2d e = vg::sphere_image_center(P1, c, 0.02);
  EXPECT_NEAR(e.x, 1223.5 + kFocal * c.x * c.z / (c.z * c.z - 0.0004), 1e-9);
  EXPECT_NEAR(e.y, 1023.5 + kFocal * c.y * c.z / (c.z * c.z - 0.0004), 1e-9);
  // A rotated camera: the dual-conic centre against a fitted silhouette (float fit: 1e-3 px).
  const cv::Matx33d K(3400, 0, 1200, 0, 3420, 1010, 0, 0, 1);
  cv::Matx33d R;
  cv::Rodrigues(cv::Vec3d(0.1, -0.2, 0.05), R);
  cv::Matx34d Rt;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Rt(i, j) = R(i, j);
    Rt(i, 3) = cv::Vec3d(-0.1, 0.02, 0.05)[i];
  }
  const cv::Matx34d P = K * Rt;
  for (const cv::Point3d& center : {cv::Point3d(0.2, 0.1, 0.8), cv::Point3d(-0.1, 0.05, 0.6)}) {
    const cv::Point2d dual = vg::sphere_image_center(P, center, 0.03);
    const cv::Point2d fitted = silhouette_center(P, center, 0.03);
    EXPECT_LT(cv::norm(dual - fitted), 2e-3) << center;
    EXPECT_GT(cv::norm(dual - vg::project(P, center)), 0.2) << "perspective must shift it for the test to mean anything";
  }
}

TEST(SphereImage, CorrectedTriangulationRemovesTheRSquaredOverZBias) {
  const cv::Matx34d P1 = rectified_left(1223.5, 1023.5), P2 = rectified_right(1223.5, 1023.5);
  const double r = 0.02;
  for (const cv::Point3d& c : {cv::Point3d(-0.05125, 0, 0.7), cv::Point3d(0.15125, 0.01, 0.7), cv::Point3d(0, 0, 1.2)}) {
    const cv::Point2d l = silhouette_center(P1, c, r), rr = silhouette_center(P2, c, r);
    const cv::Point3d plain = vg::triangulate_pixel_offset(P1, P2, l, rr);
    EXPECT_NEAR(plain.z - c.z, -r * r / c.z, 2e-6) << c;  // the bias the header predicts
    double residual = -1;
    const cv::Point3d corrected = vg::triangulate_sphere_center(P1, P2, l, rr, r, &residual);
    EXPECT_LT(cv::norm(corrected - c), 2e-6) << c;  // limited by the float ellipse fit
    EXPECT_LT(residual, 2e-3);
  }
}

TEST(Rectified, Eq14MatchesProjection) {
  vg::RectifiedPair pair{kFocal, kBaseline, {1223.5, 1023.5}, 1223.5};
  const cv::Matx34d P1 = rectified_left(1223.5, 1023.5), P2 = rectified_right(1223.5, 1023.5);
  for (const cv::Point3d& X : test_points()) {
    const cv::Point2d l = vg::project(P1, X), r = vg::project(P2, X);
    EXPECT_LT(distance(vg::triangulate_rectified(pair, l, l.x - r.x), X), kExact) << X;
  }
}

TEST(Rectified, DirectAndQAgreeWithOpenCvsRectificationWithoutZeroDisparity) {
  // Without CALIB_ZERO_DISPARITY the principal points differ (cx1 != cx2); OpenCV's own P1, P2, Q.
  const cv::Matx33d K(kFocal, 0, 1223.5, 0, kFocal, 1023.5, 0, 0, 1);
  cv::Matx33d R;
  cv::Rodrigues(cv::Vec3d(0.01, 0.03, -0.02), R);
  const cv::Vec3d T(-kBaseline, 0.002, 0.003);
  cv::Mat R1, R2, P1m, P2m, Qm;
  cv::stereoRectify(K, cv::noArray(), K, cv::noArray(), cv::Size(2448, 2048), R, T, R1, R2, P1m, P2m, Qm, 0, -1);
  const cv::Matx34d P1(P1m), P2(P2m);
  const cv::Matx44d Q(Qm);
  ASSERT_GT(std::abs(P1(0, 2) - P2(0, 2)), 1.0) << "the test needs distinct principal points";
  vg::RectifiedPair pair{P1(0, 0), -P2(0, 3) / P2(0, 0), {P1(0, 2), P1(1, 2)}, P2(0, 2)};
  for (const cv::Point3d& X : test_points()) {
    const cv::Point2d l = vg::project(P1, X), r = vg::project(P2, X);
    const double d = l.x - r.x;
    EXPECT_LT(distance(vg::triangulate_rectified(pair, l, d), X), kExact) << X;
    EXPECT_LT(distance(vg::triangulate_with_q(Q, l, d), X), kExact) << X;
  }
}

// The covariance of a rectified point is the linearised propagation of the pixel and disparity
// noise: checked against the sample covariance of 40 000 noisy triangulations (at 0.3 px of
// disparity noise on ~100 px the linearisation is good to well under 1 %; the sampling error of a
// variance is sqrt(2/N) = 0.7 %, so 4 % bounds both), and sigma_Z = Z^2 sigma_d / (f B) exactly.
TEST(Rectified, CovarianceIsThePropagatedPixelAndDisparityNoise) {
  vg::RectifiedPair pair{kFocal, kBaseline, {1223.5, 1023.5}, 1223.5};
  const cv::Point2d pixel(1500.25, 900.75);
  const double disparity = 100.0, pixel_sigma = 0.8, disparity_sigma = 0.3;
  const cv::Matx33d analytic = vg::rectified_point_covariance(pair, pixel, disparity, pixel_sigma, disparity_sigma);
  const cv::Point3d X = vg::triangulate_rectified(pair, pixel, disparity);
  EXPECT_NEAR(std::sqrt(analytic(2, 2)), X.z * X.z * disparity_sigma / (kFocal * kBaseline), 1e-12);
  cv::RNG rng(7);
  constexpr int kSamples = 40000;
  cv::Matx33d sample = cv::Matx33d::zeros();
  for (int i = 0; i < kSamples; ++i) {
    const cv::Point2d noisy(pixel.x + rng.gaussian(pixel_sigma), pixel.y + rng.gaussian(pixel_sigma));
    const double noisy_disparity = disparity + rng.gaussian(disparity_sigma);
    const cv::Point3d e = vg::triangulate_rectified(pair, noisy, noisy_disparity) - X;
    const cv::Vec3d v(e.x, e.y, e.z);
    sample += v * v.t() * (1.0 / kSamples);
  }
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(sample(r, r), analytic(r, r), 0.04 * analytic(r, r)) << "variance " << r;
    for (int c = 0; c < r; ++c)
      EXPECT_NEAR(sample(r, c), analytic(r, c), 0.04 * std::sqrt(analytic(r, r) * analytic(c, c))) << r << "," << c;
  }
}

TEST(Rectified, DisparityBehindTheCamerasIsAnError) {
  vg::RectifiedPair pair{kFocal, kBaseline, {1223.5, 1023.5}, 1223.5};
  EXPECT_THROW(vg::triangulate_rectified(pair, {1000, 1000}, 0.0), visionpipe::Error);
  EXPECT_THROW(vg::triangulate_rectified(pair, {1000, 1000}, -3.0), visionpipe::Error);
}

namespace {

struct GeneralRig {
  cv::Matx33d K1, K2, R;
  cv::Vec3d T;
  std::vector<double> D1, D2;
};

GeneralRig general_rig(bool distorted) {
  GeneralRig rig;
  rig.K1 = cv::Matx33d(3400, 0, 1200, 0, 3440, 1010, 0, 0, 1);  // fx != fy
  rig.K2 = cv::Matx33d(3510, 0, 1250, 0, 3480, 1030, 0, 0, 1);
  cv::Rodrigues(cv::Vec3d(0.03, -0.08, 0.02), rig.R);
  rig.T = cv::Vec3d(-0.1, 0.003, 0.008);
  if (distorted) {
    rig.D1 = {-0.08, 0.05, 0.0005, -0.0003, 0.0};
    rig.D2 = {-0.07, 0.04, -0.0004, 0.0002, 0.0};
  }
  return rig;
}

cv::Point2d project_with(const cv::Matx33d& K, const std::vector<double>& D, const cv::Matx33d& R,
                         const cv::Vec3d& T, const cv::Point3d& X) {
  std::vector<cv::Point3d> in{X};
  std::vector<cv::Point2d> out;
  cv::Vec3d rvec;
  cv::Rodrigues(R, rvec);
  cv::projectPoints(in, rvec, T, K, D.empty() ? cv::Mat() : cv::Mat(D), out);
  return out[0];
}

}  // namespace

TEST(General, ClosedFormRecoversExactPoints) {
  const GeneralRig rig = general_rig(false);
  for (const cv::Point3d& X : test_points()) {
    const cv::Point2d ul = project_with(rig.K1, {}, cv::Matx33d::eye(), {0, 0, 0}, X);
    const cv::Point2d ur = project_with(rig.K2, {}, rig.R, rig.T, X);
    const cv::Point2d a = vg::normalise_pixel(rig.K1, {}, ul), b = vg::normalise_pixel(rig.K2, {}, ur);
    for (auto equation : {vg::GeneralEquation::kHorizontal, vg::GeneralEquation::kBestConditioned}) {
      const cv::Point3d got = vg::triangulate_general(rig.K1(0, 0), a, rig.K2(0, 0), b, rig.R, rig.T, equation);
      EXPECT_LT(distance(got, X), kExact) << X;
    }
  }
}

TEST(General, AgreesWithCvTriangulatePoints) {
  const GeneralRig rig = general_rig(false);
  cv::Matx34d Rt2;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Rt2(r, c) = rig.R(r, c);
    Rt2(r, 3) = rig.T[r];
  }
  const cv::Matx34d P1 = rig.K1 * cv::Matx34d::eye(), P2 = rig.K2 * Rt2;
  const std::vector<cv::Point3d> points = test_points();
  std::vector<cv::Point2d> left, right;
  for (const auto& X : points) {
    left.push_back(vg::project(P1, X));
    right.push_back(vg::project(P2, X));
  }
  cv::Mat homogeneous;
  cv::triangulatePoints(cv::Mat(P1), cv::Mat(P2), left, right, homogeneous);
  ASSERT_EQ(homogeneous.cols, static_cast<int>(points.size()));
  for (size_t i = 0; i < points.size(); ++i) {
    const cv::Mat h = homogeneous.col(static_cast<int>(i));
    const cv::Point3d opencv(h.at<double>(0) / h.at<double>(3), h.at<double>(1) / h.at<double>(3),
                             h.at<double>(2) / h.at<double>(3));
    const cv::Point3d ours =
        vg::triangulate_general(rig.K1(0, 0), vg::normalise_pixel(rig.K1, {}, left[i]), rig.K2(0, 0),
                                vg::normalise_pixel(rig.K2, {}, right[i]), rig.R, rig.T);
    // cv::triangulatePoints solves the DLT by SVD: exact data, both exact to rounding.
    EXPECT_LT(distance(ours, opencv), 1e-8) << points[i];
    EXPECT_LT(distance(ours, points[i]), kExact) << points[i];
  }
}

TEST(General, UndistortsBeforeTriangulating) {
  const GeneralRig rig = general_rig(true);
  double worst = 0, worst_ignoring = 0;
  for (const cv::Point3d& X : test_points()) {
    const cv::Point2d ul = project_with(rig.K1, rig.D1, cv::Matx33d::eye(), {0, 0, 0}, X);
    const cv::Point2d ur = project_with(rig.K2, rig.D2, rig.R, rig.T, X);
    const cv::Point3d got = vg::triangulate_general(rig.K1(0, 0), vg::normalise_pixel(rig.K1, rig.D1, ul),
                                                    rig.K2(0, 0), vg::normalise_pixel(rig.K2, rig.D2, ur),
                                                    rig.R, rig.T);
    const cv::Point3d ignoring = vg::triangulate_general(rig.K1(0, 0), vg::normalise_pixel(rig.K1, {}, ul),
                                                         rig.K2(0, 0), vg::normalise_pixel(rig.K2, {}, ur),
                                                         rig.R, rig.T);
    worst = std::max(worst, distance(got, X));
    worst_ignoring = std::max(worst_ignoring, distance(ignoring, X));
  }
  // cv::undistortPoints inverts the distortion iteratively; its residual, not ours, sets the bound.
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(worst_ignoring, 100 * worst) << "the distortion must matter for this test to mean anything";
}

TEST(General, VerticalBaselineNeedsTheVerticalEquation) {
  const cv::Matx33d K(3000, 0, 1000, 0, 3000, 800, 0, 0, 1);
  const cv::Matx33d R = cv::Matx33d::eye();
  const cv::Vec3d T(0, -0.1, 0);  // right camera straight below the left one
  const cv::Point3d X(0.05, 0.02, 0.8);
  const cv::Point2d a = vg::normalise_pixel(K, {}, project_with(K, {}, R, {0, 0, 0}, X));
  const cv::Point2d b = vg::normalise_pixel(K, {}, project_with(K, {}, R, T, X));
  EXPECT_THROW(vg::triangulate_general(3000, a, 3000, b, R, T, vg::GeneralEquation::kHorizontal), visionpipe::Error);
  EXPECT_LT(distance(vg::triangulate_general(3000, a, 3000, b, R, T, vg::GeneralEquation::kVertical), X), kExact);
  EXPECT_LT(distance(vg::triangulate_general(3000, a, 3000, b, R, T, vg::GeneralEquation::kBestConditioned), X),
            kExact);
}

TEST(RobustStatistic, MedianMeanTrimmedMean) {
  std::vector<float> odd{5, 1, 9, 3, 7};
  EXPECT_DOUBLE_EQ(vg::robust_statistic(odd, vg::Statistic::kMedian), 5.0);
  std::vector<float> even{4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(vg::robust_statistic(even, vg::Statistic::kMedian), 2.5);
  std::vector<float> mean{1, 2, 3, 10};
  EXPECT_DOUBLE_EQ(vg::robust_statistic(mean, vg::Statistic::kMean), 4.0);
  // 10 values, 20 % trimmed at each end: the two smallest and two largest go.
  std::vector<float> trimmed{-100, 1, 2, 3, 4, 5, 6, 7, 8, 1000};
  EXPECT_DOUBLE_EQ(vg::robust_statistic(trimmed, vg::Statistic::kTrimmedMean, 0.2), 4.5);
  std::vector<float> one{42};
  EXPECT_DOUBLE_EQ(vg::robust_statistic(one, vg::Statistic::kTrimmedMean, 0.4), 42.0);
  std::vector<float> empty;
  EXPECT_THROW(vg::robust_statistic(empty, vg::Statistic::kMedian), visionpipe::Error);
  EXPECT_THROW(vg::parse_statistic("mode"), visionpipe::Error);
}
