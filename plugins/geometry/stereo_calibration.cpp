#include "stereo_calibration.hpp"

#include "stereo/geometry_from_calibration.hpp"

#include <opencv2/calib3d.hpp>

namespace visionpipe::geometry {

void StereoCalibrationStage::Params::declare(ParamBinder<Params>& b) {
  b.field("calibration", &Params::calibration,
          "stereo calibration file: ours (calib.stereo_calibrate) or OpenCV's intrinsics.yml")
      .path().required();
  b.field("extrinsics", &Params::extrinsics,
          "OpenCV's extrinsics.yml (R, T) when `calibration` has none; empty = extrinsics.yml beside it")
      .path();
  b.field("alpha", &Params::alpha, "stereoRectify's free scaling for the P1, P2, Q of the packet").range(-1, 1);
  b.field("zero_disparity", &Params::zero_disparity, "CALIB_ZERO_DISPARITY for the P1, P2, Q of the packet");
  b.field("translation_scale", &Params::translation_scale,
          "metres per unit of T in the file: 1 for calib.stereo_calibrate's files, the square size for "
          "OpenCV's stereo_calib sample files")
      .range(1e-9, 1e9);
  b.field("frame", &Params::frame, "coordinate frame name of the rectified left camera").check(checks::non_empty());
}

void StereoCalibrationStage::open(const OpenContext&) {
  calibration_ = calib::load_stereo_calibration(params_.calibration, params_.extrinsics);
  geometry_.reset();
  frames_ = 0;
}

void StereoCalibrationStage::build(cv::Size image_size, const std::string& left_camera,
                                   const std::string& right_camera) {
  const cv::Mat T = calibration_.T * params_.translation_scale;
  cv::Mat R1, R2, P1, P2, Q;
  cv::Rect valid_left, valid_right;
  try {
    cv::stereoRectify(calibration_.K1, calibration_.D1, calibration_.K2, calibration_.D2, image_size, calibration_.R, T,
                      R1, R2, P1, P2, Q, params_.zero_disparity ? cv::CALIB_ZERO_DISPARITY : 0, params_.alpha,
                      image_size, &valid_left, &valid_right);
  } catch (const cv::Exception& e) {
    VP_THROW("cannot compute the rectification of calibration '" << calibration_.source << "': " << e.err);
  }
  auto g = stereo::geometry_from_calibration(calibration_, T, {R1, R2, P1, P2, Q, valid_left, valid_right}, image_size,
                                             image_size, cv::norm(T), params_.frame);
  if (!left_camera.empty()) g->left_camera = left_camera;
  if (!right_camera.empty()) g->right_camera = right_camera;
  geometry_ = std::move(g);
}

void StereoCalibrationStage::process(ProcessContext& ctx) {
  const Image& left = ctx.require(kLeft);
  const Image& right = ctx.require(kRight);
  const std::uint64_t frame = ctx.frame_index();
  stereo::check_calibrated_pair(left, right, frame);
  // OpenCV's files give no image size: the first frame's is taken, and later frames must match.
  const cv::Size calibrated = !calibration_.image_size.empty() ? calibration_.image_size
                              : geometry_                      ? geometry_->calibration_image_size
                                                               : left.mat.size();
  if (left.mat.size() != calibrated)
    VP_THROW("frame " << frame << ": images are " << left.mat.cols << "x" << left.mat.rows << " but the calibration '"
                      << calibration_.source << "' is for " << calibrated.width << "x" << calibrated.height
                      << (calibration_.image_size.empty() ? " (the size of the first frame; the file gives none)" : ""));
  if (!geometry_) build(calibrated, left.camera, right.camera);
  ctx.put_shared(kGeometry, geometry_);
  ++frames_;
}

Metrics StereoCalibrationStage::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  if (geometry_) m.values["baseline_m"] = geometry_->baseline_m;
  return m;
}

}  // namespace visionpipe::geometry
