#include "stereo_calibration.hpp"

#include <opencv2/calib3d.hpp>

#include <visionpipe/common/stereo_calibration.hpp>

namespace visionpipe::geometry {

void StereoCalibrationStage::Params::declare(ParamBinder<Params>& b) {
  common::declare_calibration_file_params(b);
  b.field("alpha", &Params::alpha, "stereoRectify's free scaling for the P1, P2, Q of the packet").range(-1, 1);
  b.field("zero_disparity", &Params::zero_disparity, "CALIB_ZERO_DISPARITY for the P1, P2, Q of the packet");
}

void StereoCalibrationStage::open(const OpenContext&) {
  calibration_ = common::load_stereo_calibration(params_.calibration, params_.extrinsics);
  geometry_.reset();
  frames_ = 0;
}

void StereoCalibrationStage::reconfigure(const OpenContext& ctx, const Params& params) {
  // Read now, so that a bad file fails before the frame it was meant for; the geometry is made
  // again at the next frame (it takes the images' camera names).
  common::StereoCalibration calibration = common::load_stereo_calibration(params.calibration, params.extrinsics);
  params_ = params;
  calibration_ = std::move(calibration);
  geometry_.reset();
  ctx.log(LogLevel::kInfo, "calibration '" + calibration_.source + "'");
}

void StereoCalibrationStage::build(cv::Size image_size, const std::string& left_camera,
                                   const std::string& right_camera) {
  const cv::Mat T = calibration_.T * params_.translation_scale;
  const common::BouguetRectification rectification =
      common::bouguet_rectify(calibration_, T, image_size, image_size, params_.zero_disparity, params_.alpha);
  auto g = common::geometry_from_calibration(calibration_, T, rectification, image_size, image_size, cv::norm(T),
                                             params_.frame);
  if (!left_camera.empty()) g->left_camera = left_camera;
  if (!right_camera.empty()) g->right_camera = right_camera;
  geometry_ = std::move(g);
}

void StereoCalibrationStage::process(ProcessContext& ctx) {
  const Image& left = ctx.require(kLeft);
  const Image& right = ctx.require(kRight);
  const std::uint64_t frame = ctx.frame_index();
  common::check_calibrated_pair(left, right, frame);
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
