#include "rectify.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/common/interpolation.hpp>
#include <visionpipe/common/stereo_calibration.hpp>
#include <visionpipe/common/undistort_points.hpp>

namespace visionpipe::stereo {

namespace {

// True when the fixed-point map (CV_16SC2 integer part, CV_16UC1 fraction-table index) sends
// every pixel of an image of `size` onto itself with no fraction: remap would copy it exactly.
bool is_identity_map(const cv::Mat& integer, const cv::Mat& fraction, cv::Size size) {
  if (integer.size() != size || integer.type() != CV_16SC2 || fraction.type() != CV_16UC1) return false;
  for (int y = 0; y < size.height; ++y) {
    const cv::Vec2s* xy = integer.ptr<cv::Vec2s>(y);
    const std::uint16_t* part = fraction.ptr<std::uint16_t>(y);
    for (int x = 0; x < size.width; ++x)
      if (xy[x][0] != x || xy[x][1] != y || part[x] != 0) return false;
  }
  return true;
}

}  // namespace

void Rectify::Params::declare(ParamBinder<Params>& b) {
  common::declare_calibration_file_params(b, false);
  b.field("alpha", &Params::alpha,
          "free scaling: 0 = only valid pixels, 1 = every source pixel kept, -1 = OpenCV's default; for a "
          "fisheye calibration cv::fisheye's balance (same ends; -1 = 0)")
      .range(-1, 1);
  b.field("rectified_focal_px", &Params::rectified_focal_px,
          "focal length of the rectified views, principal point at their centre; 0 = what alpha (and fov_scale) "
          "give. Sets the rectified field: 2 atan(width / 2 / f) across (130 deg at 858 px for f = 200 px)")
      .unit("px").range(0, 1e6).reconfigurable();
  b.field("fov_scale", &Params::fov_scale,
          "fisheye calibrations only: cv::fisheye's fov_scale, the focal length alpha (balance) chose divided by "
          "this (> 1 = a wider rectified field, coarser pixels); ignored when rectified_focal_px is set")
      .range(0.1, 10);
  b.field("output_width", &Params::output_width, "rectified image width; 0 = the input width")
      .unit("px").range(0, 32768);
  b.field("output_height", &Params::output_height, "rectified image height; 0 = the input height")
      .unit("px").range(0, 32768);
  b.field("zero_disparity", &Params::zero_disparity,
          "CALIB_ZERO_DISPARITY: both views share the principal point (points at infinity have d = 0)");
  b.field("interpolation", &Params::interpolation, "remap interpolation")
      .choices({"nearest", "linear", "cubic", "lanczos4"});
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.fov_scale != 1.0 && p.rectified_focal_px > 0)
      issues.push_back({"fov_scale", "rectified_focal_px sets the rectified focal length; fov_scale would be "
                                     "ignored (leave it at 1)"});
    if (p.rectified_focal_px > 0 && !p.zero_disparity)
      issues.push_back({"rectified_focal_px", "a given rectified focal length puts both principal points at the "
                                              "centre: it needs zero_disparity true"});
    if ((p.output_width == 0) != (p.output_height == 0))
      issues.push_back({p.output_width == 0 ? "output_width" : "output_height",
                        "set both output_width and output_height, or neither (0 = the input size)"});
  });
}

void Rectify::open(const OpenContext&) {
  frames_ = 0;
  load();
}

void Rectify::reconfigure(const OpenContext& ctx, const Params& params) {
  // A file that cannot be read fails here, before the frame it was meant for.
  const cv::Size previous = image_size_;
  params_ = params;
  load();
  if (image_size_.empty() && !previous.empty()) build(previous);
  ctx.log(LogLevel::kInfo, "calibration '" + calibration_.source + "'");
}

void Rectify::load() {
  image_size_ = {};
  geometry_.reset();
  calibration_packet_ = nullptr;
  have_calibration_ = !params_.calibration.empty();
  if (!have_calibration_) return;  // from the `calibration` input
  calibration_ = common::load_stereo_calibration(params_.calibration, params_.extrinsics);
  if (!calibration_.image_size.empty()) build(calibration_.image_size);
}

void Rectify::take_calibration_packet(const Packet& packet, std::uint64_t frame) {
  if (packet.payload_address() == calibration_packet_) return;
  const StereoGeometry& g = *packet.as<StereoGeometry>();
  calibration_ = common::calibration_from_geometry(
      g, "the calibration input (" + g.left_camera + ", " + g.right_camera + ")");
  if (calibration_.image_size.empty())
    VP_THROW("frame " << frame << ": the calibration input gives no calibrated image size");
  calibration_packet_ = packet.payload_address();
  have_calibration_ = true;
  image_size_ = {};
  build(calibration_.image_size);
}

void Rectify::build(cv::Size image_size) {
  const cv::Size out_size = params_.output_width > 0 ? cv::Size(params_.output_width, params_.output_height) : image_size;
  // A packet's T is in metres already; a file's is in its own unit.
  const cv::Mat T = calibration_packet_ ? calibration_.T : calibration_.T * params_.translation_scale;
  const common::BouguetRectification rectification =
      common::bouguet_rectify(calibration_, T, image_size, out_size, params_.zero_disparity, params_.alpha,
                              params_.rectified_focal_px, params_.fov_scale);
  const cv::Mat& P1 = rectification.P1;
  const cv::Mat& P2 = rectification.P2;
  const std::string what = "calibration '" + calibration_.source + "'";
  common::undistort_rectify_map(calibration_.K1, calibration_.D1, calibration_.lens, rectification.R1, P1, out_size,
                                CV_16SC2, map_left_x_, map_left_y_, "the left camera of " + what);
  common::undistort_rectify_map(calibration_.K2, calibration_.D2, calibration_.lens, rectification.R2, P2, out_size,
                                CV_16SC2, map_right_x_, map_right_y_, "the right camera of " + what);
  left_identity_ = is_identity_map(map_left_x_, map_left_y_, image_size);
  right_identity_ = is_identity_map(map_right_x_, map_right_y_, image_size);
  const double focal_px = P1.at<double>(0, 0);
  // P2(0,3) = -f * baseline along the rectified x axis (Bouguet puts the whole baseline there).
  const double baseline_m = focal_px > 0 ? std::abs(P2.at<double>(0, 3)) / focal_px : cv::norm(T);
  geometry_ = common::geometry_from_calibration(calibration_, T, rectification, out_size,
                                        image_size, baseline_m, params_.frame);
  image_size_ = image_size;
}

void Rectify::process(ProcessContext& ctx) {
  const Image& left = ctx.require(kLeftIn);
  const Image& right = ctx.require(kRightIn);
  const std::uint64_t frame = ctx.frame_index();
  common::check_calibrated_pair(left, right, frame);
  if (const Packet* packet = ctx.input(kCalibrationIn.name)) take_calibration_packet(*packet, frame);
  if (!have_calibration_)
    VP_THROW("frame " << frame << ": no calibration: the `calibration` file is empty and the `calibration` input "
                         "gave no packet this frame");
  if (image_size_.empty()) build(left.mat.size());
  if (left.mat.size() != image_size_)
    VP_THROW("frame " << frame << ": images are " << left.mat.cols << "x" << left.mat.rows << " but the calibration '"
                      << calibration_.source << "' is for " << image_size_.width << "x" << image_size_.height
                      << (calibration_.image_size.empty() ? " (the size of the first frame; the file gives none)" : ""));
  const int interpolation = common::interpolation_flag(params_.interpolation);
  auto rectify_view = [&](const InputPort<Image>& in, const OutputPort<Image>& out, const Image& image,
                          bool identity, const cv::Mat& map_x, const cv::Mat& map_y) {
    if (identity) return ctx.emit(out.name, *ctx.input(in.name));
    Image rectified{cv::Mat(), image.camera};
    cv::remap(image.mat, rectified.mat, map_x, map_y, interpolation, cv::BORDER_CONSTANT);
    ctx.put(out, std::move(rectified));
  };
  rectify_view(kLeftIn, kLeftOut, left, left_identity_, map_left_x_, map_left_y_);
  rectify_view(kRightIn, kRightOut, right, right_identity_, map_right_x_, map_right_y_);
  if (left_identity_) ++passed_through_;
  if (right_identity_) ++passed_through_;
  ctx.put_shared(kGeometry, geometry_);
  ++frames_;
}

Metrics Rectify::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["passed_through_count"] = static_cast<double>(passed_through_);
  if (geometry_) {
    m.values["baseline_m"] = geometry_->baseline_m;
    m.values["focal_px"] = geometry_->focal_px;
  }
  return m;
}

}  // namespace visionpipe::stereo
