#include "undistort.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/common/interpolation.hpp>
#include <visionpipe/common/undistort_points.hpp>

namespace visionpipe::image {

void Undistort::Params::declare(ParamBinder<Params>& b) {
  b.field("calibration", &Params::calibration,
          "rig file, sim scene file (their rig.cameras) or stereo calibration file (cameras left, right)")
      .path().required();
  b.field("camera", &Params::camera, "the camera's name in the file (left or right for a stereo calibration)")
      .required().check(checks::non_empty());
  b.field("alpha", &Params::alpha,
          "-1 = keep the calibrated camera matrix; 0..1 = cv::getOptimalNewCameraMatrix (0 only valid "
          "pixels, 1 every source pixel)")
      .range(-1, 1);
  b.field("interpolation", &Params::interpolation, "remap interpolation")
      .choices({"nearest", "linear", "cubic", "lanczos4"});
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.alpha < 0 && p.alpha != -1) issues.push_back({"alpha", "is -1 (keep K) or in [0, 1]"});
  });
}

void Undistort::open(const OpenContext&) {
  frames_ = 0;
  camera_ = common::load_camera_intrinsics(params_.calibration, params_.camera);
  image_size_ = {};
  if (!camera_.image_size.empty()) build(camera_.image_size);
}

void Undistort::build(cv::Size image_size) {
  const std::string what = "camera '" + camera_.camera + "' of '" + camera_.source + "'";
  try {
    if (params_.alpha < 0)
      new_K_ = camera_.K.clone();
    else if (camera_.lens == LensModel::kFisheye)
      cv::fisheye::estimateNewCameraMatrixForUndistortRectify(camera_.K, camera_.D, image_size, cv::Matx33d::eye(),
                                                              new_K_, params_.alpha);
    else
      new_K_ = cv::getOptimalNewCameraMatrix(camera_.K, camera_.D, image_size, params_.alpha);
  } catch (const cv::Exception& e) {
    VP_THROW("cannot undistort " << what << ": " << e.err);
  }
  common::undistort_rectify_map(camera_.K, camera_.D, camera_.lens, cv::Mat(), new_K_, image_size, CV_16SC2, map_x_,
                                map_y_, what);
  image_size_ = image_size;
}

void Undistort::process(ProcessContext& ctx) {
  const Image& in = ctx.require(kIn);
  const std::uint64_t frame = ctx.frame_index();
  if (in.mat.empty()) VP_THROW("frame " << frame << ": the image is empty");
  if (camera_.named_camera && !in.camera.empty() && in.camera != camera_.camera)
    VP_THROW("frame " << frame << ": the image is from camera '" << in.camera << "' but the stage undistorts camera '"
                      << camera_.camera << "' of '" << camera_.source << "'");
  if (image_size_.empty()) build(in.mat.size());
  if (in.mat.size() != image_size_)
    VP_THROW("frame " << frame << ": the image is " << in.mat.cols << "x" << in.mat.rows << " but camera '"
                      << camera_.camera << "' of '" << camera_.source << "' is " << image_size_.width << "x"
                      << image_size_.height);
  const int interpolation = common::interpolation_flag(params_.interpolation);
  Image out{cv::Mat(), in.camera, in.source};
  cv::remap(in.mat, out.mat, map_x_, map_y_, interpolation, cv::BORDER_CONSTANT);
  ctx.put(kOut, std::move(out));
  ++frames_;
}

Metrics Undistort::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  if (!new_K_.empty()) {
    m.values["fx_px"] = new_K_.at<double>(0, 0);
    m.values["fy_px"] = new_K_.at<double>(1, 1);
    m.values["cx_px"] = new_K_.at<double>(0, 2);
    m.values["cy_px"] = new_K_.at<double>(1, 2);
  }
  return m;
}

}  // namespace visionpipe::image
