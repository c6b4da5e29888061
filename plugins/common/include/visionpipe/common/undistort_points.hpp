// Points of a distorted camera image moved to a rectified (or any pinhole) view: what
// cv::undistortPoints does, solved by Newton's method so that it converges for strong distortion.
//
// cv::undistortPoints inverts the lens model by a fixed-point iteration, which converges only
// while the distortion is mild: on a flat port's fitted rational model
// (share/rigs/panoramic_pair_underwater.yaml, 1.86 times the paraxial radius at the corners) it
// runs off by thousands of pixels near the border. Here each point solves distort(x, y) = (xd, yd)
// by damped Newton steps on the 2x2 system (a numeric Jacobian; a step that does not lower the
// residual is halved), to 1e-12 in normalised coordinates, walking out from the image centre in
// eight steps so that it stays on the model's branch (a fitted model may have other roots
// beyond the image). The model is OpenCV's: k1 k2 p1 p2
// [k3 [k4 k5 k6 [s1 s2 s3 s4]]]; the 14-coefficient tilted model is refused unless its tilt is
// zero. Used by stereo.rectify_detections.
// A fisheye (equidistant, LensModel::kFisheye, k1..k4) is inverted by cv::fisheye::undistortPoints,
// which already takes Newton steps on the scalar theta_d(theta) (here 50 of them, to 1e-14): its
// image radius is one monotonic polynomial in the angle, so there is no branch to lose.
//
// The other helpers below dispatch on the lens model to OpenCV's two families (cv:: and
// cv::fisheye::), so that a stage that undistorts points or images of a calibrated camera handles
// both models in one place.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/geometry_types.hpp>

namespace visionpipe::common {

// Normalised undistorted -> normalised distorted, OpenCV's model (distortion as OpenCV orders it).
cv::Point2d distort_normalized(const cv::Point2d& undistorted, const std::vector<double>& distortion);

// The pixel `point` of a camera (K, distortion) in the view (R, P): P R K^-1-with-the-lens-undone.
// nullopt when Newton's method does not reach the point (outside the model's reach, or behind the
// view after R). Throws for a distortion vector OpenCV would not accept or a non-zero tilt.
// For a fisheye, distortion is k1..k4 (anything else throws).
std::optional<cv::Point2d> undistort_point(const cv::Point2d& point, const cv::Matx33d& K,
                                           const std::vector<double>& distortion, const cv::Matx33d& R,
                                           const cv::Matx34d& P, LensModel lens = LensModel::kPinhole);

// Pixels of a camera (K, D, lens) undistorted: normalised (x, y) = (X/Z, Y/Z) when new_K is empty,
// else the pixels of the distortion-free camera new_K. cv::undistortPoints or
// cv::fisheye::undistortPoints (OpenCV's default iterations, as the callers had). Throws naming
// `what` when OpenCV refuses the calibration.
std::vector<cv::Point2d> undistort_pixels(const std::vector<cv::Point2d>& pixels, const cv::Mat& K, const cv::Mat& D,
                                          LensModel lens, const cv::Mat& new_K, const std::string& what);

// Camera-frame points -> pixels of the camera (K, D, lens): cv::projectPoints or
// cv::fisheye::projectPoints, no rotation or translation.
std::vector<cv::Point2d> project_to_pixels(const std::vector<cv::Point3d>& points, const cv::Mat& K, const cv::Mat& D,
                                           LensModel lens, const std::string& what);

// The undistort(-rectify) maps of one camera: cv::initUndistortRectifyMap or
// cv::fisheye::initUndistortRectifyMap (R empty = identity). Throws naming `what`.
void undistort_rectify_map(const cv::Mat& K, const cv::Mat& D, LensModel lens, const cv::Mat& R, const cv::Mat& P,
                           cv::Size size, int map_type, cv::Mat& map1, cv::Mat& map2, const std::string& what);

}  // namespace visionpipe::common
