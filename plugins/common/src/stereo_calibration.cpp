#include "visionpipe/common/stereo_calibration.hpp"

#include <opencv2/calib3d.hpp>

namespace visionpipe::common {
namespace {

// Elements of a CV_64F matrix in storage order (a 1xN distortion vector as OpenCV orders it).
std::vector<double> to_vector(const cv::Mat& m) {
  std::vector<double> v;
  for (int i = 0; i < static_cast<int>(m.total()); ++i) v.push_back(m.at<double>(i));
  return v;
}

}  // namespace

BouguetRectification bouguet_rectify(const StereoCalibration& calibration, const cv::Mat& T_m, cv::Size image_size,
                                     cv::Size rectified_size, bool zero_disparity, double alpha, double focal_px,
                                     double fov_scale) {
  BouguetRectification r;
  const int flags = zero_disparity ? cv::CALIB_ZERO_DISPARITY : 0;
  try {
    if (calibration.lens == LensModel::kFisheye) {
      // cv::fisheye computes no valid-pixel rectangles: the ROIs stay empty.
      cv::fisheye::stereoRectify(calibration.K1, calibration.D1, calibration.K2, calibration.D2, image_size,
                                 calibration.R, T_m, r.R1, r.R2, r.P1, r.P2, r.Q, flags, rectified_size,
                                 alpha < 0 ? 0.0 : alpha, fov_scale);
    } else {
      cv::stereoRectify(calibration.K1, calibration.D1, calibration.K2, calibration.D2, image_size, calibration.R, T_m,
                        r.R1, r.R2, r.P1, r.P2, r.Q, flags, alpha, rectified_size, &r.valid_roi_left,
                        &r.valid_roi_right);
    }
  } catch (const cv::Exception& e) {
    VP_THROW("cannot rectify with calibration '" << calibration.source << "': " << e.err);
  }
  if (focal_px > 0) {
    if (!zero_disparity) VP_THROW("a given rectified focal length needs zero_disparity (one principal point)");
    const cv::Size size = rectified_size.empty() ? image_size : rectified_size;
    const double cx = (size.width - 1) / 2.0, cy = (size.height - 1) / 2.0;
    // Bouguet puts the whole baseline on x: P2(0,3) = f Tx, with Tx the rectified translation.
    const double tx = r.P2.at<double>(0, 3) / r.P2.at<double>(0, 0);
    for (cv::Mat* P : {&r.P1, &r.P2}) {
      *P = cv::Mat::zeros(3, 4, CV_64F);
      P->at<double>(0, 0) = P->at<double>(1, 1) = focal_px;
      P->at<double>(0, 2) = cx;
      P->at<double>(1, 2) = cy;
      P->at<double>(2, 2) = 1.0;
    }
    r.P2.at<double>(0, 3) = focal_px * tx;
    r.Q = (cv::Mat_<double>(4, 4) << 1, 0, 0, -cx, 0, 1, 0, -cy, 0, 0, 0, focal_px, 0, 0, -1.0 / tx, 0);
    r.valid_roi_left = r.valid_roi_right = cv::Rect();
  }
  return r;
}

std::shared_ptr<StereoGeometry> geometry_from_calibration(const StereoCalibration& calibration, const cv::Mat& T_m,
                                                          const BouguetRectification& rectification,
                                                          cv::Size rectified_size, cv::Size calibration_size,
                                                          double baseline_m, const std::string& frame) {
  const BouguetRectification& r = rectification;
  auto g = std::make_shared<StereoGeometry>();
  g->P1 = cv::Matx34d(r.P1);
  g->P2 = cv::Matx34d(r.P2);
  g->Q = cv::Matx44d(r.Q);
  g->R1 = cv::Matx33d(r.R1);
  g->R2 = cv::Matx33d(r.R2);
  g->focal_px = r.P1.at<double>(0, 0);
  g->baseline_m = baseline_m;
  g->principal_left = {r.P1.at<double>(0, 2), r.P1.at<double>(1, 2)};
  g->principal_right = {r.P2.at<double>(0, 2), r.P2.at<double>(1, 2)};
  g->image_size = rectified_size;
  g->valid_roi_left = r.valid_roi_left;
  g->valid_roi_right = r.valid_roi_right;
  g->K1 = cv::Matx33d(calibration.K1);
  g->K2 = cv::Matx33d(calibration.K2);
  g->D1 = to_vector(calibration.D1);
  g->D2 = to_vector(calibration.D2);
  g->lens = calibration.lens;
  g->R = cv::Matx33d(calibration.R);
  g->T = cv::Vec3d(T_m.at<double>(0), T_m.at<double>(1), T_m.at<double>(2));
  g->calibration_image_size = calibration_size;
  g->frame = frame;
  return g;
}

StereoCalibration calibration_from_geometry(const StereoGeometry& g, const std::string& source) {
  StereoCalibration c;
  c.lens = g.lens;
  c.K1 = cv::Mat(g.K1).clone();
  c.K2 = cv::Mat(g.K2).clone();
  // No distortion values: an empty matrix, which OpenCV reads as none (a 1x0 one it refuses).
  const auto row = [](const std::vector<double>& d) { return d.empty() ? cv::Mat() : cv::Mat(d, true).reshape(1, 1); };
  c.D1 = row(g.D1);
  c.D2 = row(g.D2);
  c.R = cv::Mat(g.R).clone();
  c.T = (cv::Mat_<double>(3, 1) << g.T[0], g.T[1], g.T[2]);
  c.image_size = g.calibration_image_size;
  c.source = source;
  return c;
}

void check_calibrated_pair(const Image& left, const Image& right, std::uint64_t frame) {
  if (left.mat.empty() || right.mat.empty())
    VP_THROW("frame " << frame << ": the " << (left.mat.empty() ? "left" : "right") << " image is empty");
  if (left.mat.size() != right.mat.size())
    VP_THROW("frame " << frame << ": left image is " << left.mat.cols << "x" << left.mat.rows << " but right is "
                      << right.mat.cols << "x" << right.mat.rows << "; both cameras must have the calibrated size");
}

}  // namespace visionpipe::common
