#include "perturb.hpp"

#include <cmath>

#include <opencv2/calib3d.hpp>

#include <visionpipe/common/stereo_calibration.hpp>

namespace visionpipe::calib {

namespace {

constexpr double kDegToRad = CV_PI / 180.0;

cv::Vec3d unit_axis(const std::string& axis, std::uint64_t stream) {
  if (axis == "x") return {1, 0, 0};
  if (axis == "y") return {0, 1, 0};
  if (axis == "z") return {0, 0, 1};
  // A direction uniform on the sphere: a normalised Gaussian vector (cv::RNG is the same everywhere).
  cv::RNG rng(stream);
  for (;;) {
    const cv::Vec3d v(rng.gaussian(1.0), rng.gaussian(1.0), rng.gaussian(1.0));
    const double n = cv::norm(v);
    if (n > 1e-9) return v / n;
  }
}

void perturb_camera(cv::Mat& K, cv::Mat& D, LensModel lens, const Perturb::Params& p) {
  const double scale = 1.0 + p.focal_error_pct / 100.0;
  K.at<double>(0, 0) *= scale;
  K.at<double>(1, 1) *= scale;
  const double direction = p.principal_direction_deg * kDegToRad;
  K.at<double>(0, 2) += p.principal_error_px * std::cos(direction);
  K.at<double>(1, 2) += p.principal_error_px * std::sin(direction);
  if (p.distortion_k1_error != 0) {
    if (D.empty()) D = cv::Mat::zeros(1, lens == LensModel::kFisheye ? 4 : 5, CV_64F);
    D.at<double>(0) += p.distortion_k1_error;
  }
}

double principal_shift(const cv::Matx33d& a, const cv::Matx33d& b) { return std::hypot(a(0, 2) - b(0, 2), a(1, 2) - b(1, 2)); }

}  // namespace

void Perturb::Params::declare(ParamBinder<Params>& b) {
  b.field("focal_error_pct", &Params::focal_error_pct, "fx and fy scaled by 1 + this / 100").range(-50, 50).unit("pct");
  b.field("principal_error_px", &Params::principal_error_px, "principal point moved by this distance")
      .range(0, 1000).unit("px");
  b.field("principal_direction_deg", &Params::principal_direction_deg, "direction of that move, 0 = +x, 90 = +y")
      .range(-360, 360).unit("deg");
  b.field("distortion_k1_error", &Params::distortion_k1_error, "added to the radial distortion k1 (a fisheye's k1 for a fisheye calibration)").range(-10, 10);
  b.field("cameras", &Params::cameras, "whose intrinsics the three errors above change")
      .choices({"left", "right", "both"});
  b.field("rotation_error_deg", &Params::rotation_error_deg, "angle of the rotation applied to R (R' = dR R)")
      .range(0, 45).unit("deg");
  b.field("rotation_axis", &Params::rotation_axis, "axis of dR in the right camera's frame, or random (from seed)")
      .choices({"x", "y", "z", "random"});
  b.field("translation_error_mm", &Params::translation_error_mm, "length of the change of T").range(0, 10000).unit("mm");
  b.field("translation_axis", &Params::translation_axis, "direction of the change of T, or random (from seed)")
      .choices({"x", "y", "z", "random"});
  b.field("seed", &Params::seed, "draws the random axes").min(0);
  b.field("alpha", &Params::alpha, "stereoRectify's free scaling for the output's P1, P2, Q").range(-1, 1);
  b.field("zero_disparity", &Params::zero_disparity, "CALIB_ZERO_DISPARITY for the output's P1, P2, Q");
}

std::shared_ptr<StereoGeometry> Perturb::perturb(const StereoGeometry& truth) const {
  common::StereoCalibration c = common::calibration_from_geometry(truth, "calib.perturb's input calibration");
  if (params_.cameras != "right") perturb_camera(c.K1, c.D1, c.lens, params_);
  if (params_.cameras != "left") perturb_camera(c.K2, c.D2, c.lens, params_);
  const auto seed = static_cast<std::uint64_t>(params_.seed);
  const cv::Vec3d rotation_axis = unit_axis(params_.rotation_axis, seed * 2 + 1);
  const cv::Vec3d translation_axis = unit_axis(params_.translation_axis, seed * 2 + 2);
  cv::Mat dR;
  cv::Rodrigues(cv::Mat(rotation_axis * (params_.rotation_error_deg * kDegToRad)), dR);
  c.R = dR * c.R;
  c.T = c.T + cv::Mat(translation_axis * (params_.translation_error_mm / 1000.0));
  const cv::Size size = truth.calibration_image_size.empty() ? truth.image_size : truth.calibration_image_size;
  const common::BouguetRectification rectification =
      common::bouguet_rectify(c, c.T, size, size, params_.zero_disparity, params_.alpha);
  auto g = common::geometry_from_calibration(c, c.T, rectification, size, size, cv::norm(c.T), truth.frame);
  g->left_camera = truth.left_camera;
  g->right_camera = truth.right_camera;
  return g;
}

void Perturb::process(ProcessContext& ctx) {
  const Packet* in = ctx.input(kIn.name);
  const StereoGeometry& truth = ctx.require(kIn);
  // The calibration is usually the same shared value every frame: perturb it once.
  if (in->payload_address() != last_input_) {
    try {
      output_ = perturb(truth);
    } catch (const Error& e) {
      VP_THROW("frame " << ctx.frame_index() << ": " << e.what());
    }
    truth_ = in->as<StereoGeometry>();
    last_input_ = in->payload_address();
  }
  ctx.put_shared(kOut, output_);
  ++frames_;
}

Metrics Perturb::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  if (!output_ || !truth_) return m;
  const StereoGeometry &a = *truth_, &b = *output_;
  cv::Vec3d rotation;
  cv::Rodrigues(cv::Mat(b.R * a.R.t()), rotation);
  m.values["rotation_error_deg"] = cv::norm(rotation) / kDegToRad;
  m.values["translation_error_mm"] = cv::norm(b.T - a.T) * 1000.0;
  m.values["baseline_error_mm"] = (cv::norm(b.T) - cv::norm(a.T)) * 1000.0;
  m.values["focal_error_pct_left"] = (b.K1(0, 0) / a.K1(0, 0) - 1.0) * 100.0;
  m.values["focal_error_pct_right"] = (b.K2(0, 0) / a.K2(0, 0) - 1.0) * 100.0;
  m.values["principal_error_px_left"] = principal_shift(a.K1, b.K1);
  m.values["principal_error_px_right"] = principal_shift(a.K2, b.K2);
  return m;
}

}  // namespace visionpipe::calib
