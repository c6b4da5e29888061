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
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

namespace visionpipe::common {

// Normalised undistorted -> normalised distorted, OpenCV's model (distortion as OpenCV orders it).
cv::Point2d distort_normalized(const cv::Point2d& undistorted, const std::vector<double>& distortion);

// The pixel `point` of a camera (K, distortion) in the view (R, P): P R K^-1-with-the-lens-undone.
// nullopt when Newton's method does not reach the point (outside the model's reach, or behind the
// view after R). Throws for a distortion vector OpenCV would not accept or a non-zero tilt.
std::optional<cv::Point2d> undistort_point(const cv::Point2d& point, const cv::Matx33d& K,
                                           const std::vector<double>& distortion, const cv::Matx33d& R,
                                           const cv::Matx34d& P);

}  // namespace visionpipe::common
