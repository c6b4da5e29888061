// geometry: the triangulation maths behind the geometry.* stages, free of any stage plumbing so
// that tests and benchmarks can call it directly.
//
// Three ways to a 3-D point, in the units of the calibration (metres in visionpipe):
//   1. rectified disparity (static-target paper, eq. 14):  X = B·x/d, Y = B·y/d, Z = B·f/d, with
//      x, y relative to the left principal point; or through the reprojection matrix Q;
//   2. linear least squares from two 3x4 projection matrices (static-target paper, eqs. 18-23):
//      the pixel-coordinate-offset method's X = (MᵀM)⁻¹MᵀN;
//   3. the closed form for two non-rectified pinhole cameras related by R, T (binocular
//      measurement paper, eq. 11).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/geometry_types.hpp>

namespace visionpipe::geometry {

// ---- 1. rectified disparity -------------------------------------------------------------------

// Rectified pair: P1 = [f 0 cx1 0; 0 f cy 0; 0 0 1 0], P2 = [f 0 cx2 -f·B; 0 f cy 0; 0 0 1 0].
struct RectifiedPair {
  double focal_px = 0;
  double baseline = 0;          // > 0, same unit as the output
  cv::Point2d principal_left;   // (cx1, cy)
  double principal_right_x = 0; // cx2
};

// Eq. 14 of the static-target paper, with the principal points' offset taken out of the disparity
// (d' = d - (cx1 - cx2); zero with CALIB_ZERO_DISPARITY) so that it agrees with Q exactly.
// `disparity` must exceed cx1 - cx2 (a point in front of the cameras); throws visionpipe::Error else.
cv::Point3d triangulate_rectified(const RectifiedPair& pair, cv::Point2d left_px, double disparity);

// The covariance (m^2, left rectified frame) of triangulate_rectified's point when the pixel
// (left_px) has a standard deviation of `pixel_sigma` px in x and y and the disparity one of
// `disparity_sigma` px, all independent: J diag(s_p^2, s_p^2, s_d^2) J^T with J the Jacobian of
// (X, Y, Z) by (x, y, d), J = B/d [1 0 -x/d; 0 1 -y/d; 0 0 -f/d]. So s_Z = Z^2 s_d / (f B).
cv::Matx33d rectified_point_covariance(const RectifiedPair& pair, cv::Point2d left_px, double disparity,
                                       double pixel_sigma, double disparity_sigma);

// The same through Q (cv::reprojectImageTo3D's matrix): [X Y Z W]ᵀ = Q·[x y d 1]ᵀ.
cv::Point3d triangulate_with_q(const cv::Matx44d& q, cv::Point2d left_px, double disparity);

// ---- 2. pixel-coordinate offset: least squares from two projection matrices ------------------

// The linear system of eqs. 21-22: eliminating Zc1 and Zc2 from Zc·[u v 1]ᵀ = M_i·[X Y Z 1]ᵀ gives
// two rows per camera (m_jk = element of row j, column k of that camera's matrix):
//   (u1·m1_31 - m1_11)X + (u1·m1_32 - m1_12)Y + (u1·m1_33 - m1_13)Z = m1_14 - u1·m1_34
//   (v1·m1_31 - m1_21)X + (v1·m1_32 - m1_22)Y + (v1·m1_33 - m1_23)Z = m1_24 - v1·m1_34
//   (u2·m2_31 - m2_11)X + (u2·m2_32 - m2_12)Y + (u2·m2_33 - m2_13)Z = m2_14 - u2·m2_34
//   (v2·m2_31 - m2_21)X + (v2·m2_32 - m2_22)Y + (v2·m2_33 - m2_23)Z = m2_24 - v2·m2_34
// i.e. M·X = N with M 4x3 and N 4x1. (u, v) are full-image pixel coordinates: the ROI-local
// centre plus the ROI's top-left offset (Δu, Δv), eq. 20.
struct LinearSystem {
  cv::Matx43d M;
  cv::Vec4d N;
};
LinearSystem pixel_offset_system(const cv::Matx34d& P1, const cv::Matx34d& P2, cv::Point2d left_px,
                                 cv::Point2d right_px);

// Eq. 23, X = (MᵀM)⁻¹MᵀN, as the paper writes it (MᵀM is 3x3 and symmetric positive definite for
// two distinct cameras; a singular one is reported as an error).
cv::Point3d solve_least_squares(const LinearSystem& system);

// Both steps; `residual_px`, when given, receives the RMS reprojection error of the point in the
// two images (pixels): how well the two centres agree with one 3-D point.
cv::Point3d triangulate_pixel_offset(const cv::Matx34d& P1, const cv::Matx34d& P2, cv::Point2d left_px,
                                     cv::Point2d right_px, double* residual_px = nullptr);

// Pixel coordinates of a 3-D point under projection P (throws for a point on the camera plane).
cv::Point2d project(const cv::Matx34d& P, const cv::Point3d& X);

// A sphere's image is an ellipse whose centre is NOT the image of the sphere's centre: perspective
// pushes it outwards. Its exact centre under P: the sphere's dual quadric
// Q* ∝ [c·cᵀ - r²·I, c; cᵀ, 1] projects to the dual conic C* = P·Q*·Pᵀ, whose centre is the pole
// of the line at infinity, C*·(0, 0, 1)ᵀ. For P = [I|0] this is (X, Y)·Z / (Z² - r²) against the
// projected centre (X, Y)/Z: a factor 1 / (1 - r²/Z²), the same in both images of a rectified
// pair, so triangulating the ellipse centres puts the sphere r²/Z too close (0.57 mm for the
// paper's 40 mm ball at 0.7 m).
cv::Point2d sphere_image_center(const cv::Matx34d& P, const cv::Point3d& center, double radius);

// triangulate_pixel_offset for the centre of a sphere of known radius seen as two ellipse (circle)
// centres: each measured centre is moved by (projected centre - ellipse centre) at the current
// estimate and the system solved again, until the estimate moves by less than 1e-12 (the shift
// changes by ~r²/Z² of itself per step: two or three rounds).
cv::Point3d triangulate_sphere_center(const cv::Matx34d& P1, const cv::Matx34d& P2, cv::Point2d left_px,
                                      cv::Point2d right_px, double radius, double* residual_px = nullptr);

// ---- 3. general two-view closed form (binocular measurement paper, eq. 11) --------------------

// Pinhole camera in the paper's form: image coordinates relative to the principal point, one focal
// length. Pixels with fx != fy, skew or lens distortion are brought to this form by normalising
// them first (see normalise_pixel).
// p_right = R·p_left + T (N and G in the paper; OpenCV's stereoCalibrate convention).
enum class GeneralEquation { kHorizontal, kVertical, kBestConditioned };

// Z from the right image's x (the paper's equation), from its y (the same elimination on the
// second row), or from whichever of the two has the larger denominator — the x form degenerates
// when the baseline is vertical, the y form when it is horizontal.
// (xa, ya): left image coordinates relative to the principal point, in pixels of focal fa;
// (xb, yb): the same for the right camera with focal fb.
cv::Point3d triangulate_general(double fa, cv::Point2d left, double fb, cv::Point2d right,
                                const cv::Matx33d& R, const cv::Vec3d& T,
                                GeneralEquation equation = GeneralEquation::kHorizontal);

// Pixel (u, v) of a camera with intrinsics K and distortion D (OpenCV order; empty = none) to the
// paper's coordinates: K(0,0)·(x_n, y_n), (x_n, y_n) the undistorted normalised coordinates.
// A fisheye (equidistant, D = k1..k4) is undistorted by cv::fisheye::undistortPoints, even with
// D all zero (an equidistant lens with no distortion is still not a pinhole).
cv::Point2d normalise_pixel(const cv::Matx33d& K, const std::vector<double>& D, cv::Point2d pixel,
                            LensModel lens = LensModel::kPinhole);

// ---- robust statistics of disparities ---------------------------------------------------------

enum class Statistic { kMedian, kMean, kTrimmedMean };
Statistic parse_statistic(const std::string& name);  // "median" | "mean" | "trimmed_mean"

// The statistic of `values` (reordered in place). trim_fraction in [0, 0.5): the share removed at
// EACH end before averaging (kTrimmedMean only; at least one value is always kept). The median of
// an even count is the mean of the two middle values. Throws visionpipe::Error on an empty list.
double robust_statistic(std::vector<float>& values, Statistic statistic, double trim_fraction = 0.1);

}  // namespace visionpipe::geometry
