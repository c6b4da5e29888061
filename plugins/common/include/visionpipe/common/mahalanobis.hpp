// visionpipe/common: the squared Mahalanobis distance e^T S^-1 e of a 3-D difference under its
// covariance: eval.position's NEES of an estimate, fusion.multi_view's gate between measurements.
#pragma once

#include <limits>

#include <opencv2/core.hpp>

namespace visionpipe::common {

// NaN when S is singular or not positive (no distance can be trusted); a comparison with a gate
// is then false.
inline double mahalanobis_squared(const cv::Vec3d& e, const cv::Matx33d& s) {
  if (!(cv::determinant(s) > 0)) return std::numeric_limits<double>::quiet_NaN();
  return (e.t() * s.inv() * e)(0);
}

}  // namespace visionpipe::common
