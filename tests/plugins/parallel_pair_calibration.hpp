// A calibration the stage tests of tests/plugins/* build variants of: a parallel pair of two
// identical distortion-free pinholes (D = 0, R = I, the right camera `baseline_m` along +x,
// T = (-baseline_m, 0, 0)), as calib.stereo_calibrate would write it.
#pragma once

#include <opencv2/core.hpp>

#include <visionpipe/common/calibration_file.hpp>

namespace vp_test {

inline visionpipe::common::StereoCalibration parallel_pinhole_pair(double fx, double fy, cv::Point2d principal,
                                                                   double baseline_m, cv::Size image_size) {
  visionpipe::common::StereoCalibration c;
  c.K1 = (cv::Mat_<double>(3, 3) << fx, 0, principal.x, 0, fy, principal.y, 0, 0, 1);
  c.K2 = c.K1.clone();
  c.D1 = cv::Mat::zeros(1, 5, CV_64F);
  c.D2 = cv::Mat::zeros(1, 5, CV_64F);
  c.R = cv::Mat::eye(3, 3, CV_64F);
  c.T = (cv::Mat_<double>(3, 1) << -baseline_m, 0, 0);
  c.image_size = image_size;
  return c;
}

}  // namespace vp_test
