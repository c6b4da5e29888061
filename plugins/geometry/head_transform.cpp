#include "head_transform.hpp"

#include <algorithm>
#include <cmath>

#include "head_kinematics.hpp"

namespace visionpipe::geometry {

void HeadTransform::Params::declare(ParamBinder<Params>& b) {
  b.field("camera_frame", &Params::camera_frame,
          "the stereo camera's optical frame (the paper's binocular frame: its left camera), the transform's child")
      .required().check(checks::non_empty()).frame_name();
  b.field("head_frame", &Params::head_frame,
          "the head (neck) frame the pan and tilt turn in, optical axes (x right, y down, z forward) at zero angles")
      .required().check(checks::non_empty()).frame_name();
  b.field("offset_m", &Params::offset_m,
          "camera_frame's origin in head_frame at pan = tilt = 0 (the paper: -6 cm along x)")
      .unit("m").range(-10, 10).check(checks::list_size(3));
  b.field("angle_unit", &Params::angle_unit, "unit of the encoder readings (a reading's own unit must be empty or this)")
      .choices({"deg", "rad"});
  b.field("max_pan_deg", &Params::max_pan_deg, "a |pan| beyond this is an encoder fault, an error")
      .unit("deg").range(0, 180);
  b.field("max_tilt_deg", &Params::max_tilt_deg, "a |tilt| beyond this is an encoder fault, an error")
      .unit("deg").range(0, 90);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.camera_frame == p.head_frame)
      issues.push_back({"head_frame", "is camera_frame ('" + p.camera_frame + "'); the transform joins two frames"});
  });
}

double HeadTransform::angle_deg(const Scalar& angle, const char* what, double limit_deg, std::uint64_t frame) const {
  if (!angle.unit.empty() && angle.unit != params_.angle_unit)
    VP_THROW("frame " << frame << ": the " << what << " reading is in '" << angle.unit << "' but angle_unit is '"
                      << params_.angle_unit << "'");
  if (!std::isfinite(angle.value)) VP_THROW("frame " << frame << ": the " << what << " reading is not a number");
  const double deg = params_.angle_unit == "rad" ? angle.value * 180.0 / M_PI : angle.value;
  if (std::abs(deg) > limit_deg)
    VP_THROW("frame " << frame << ": the " << what << " reading " << deg << " deg is beyond max_" << what << "_deg "
                      << limit_deg << " (an encoder fault?)");
  return deg;
}

void HeadTransform::open(const OpenContext&) {
  transforms_ = 0;
  max_pan_deg_ = max_tilt_deg_ = 0;
}

void HeadTransform::process(ProcessContext& ctx) {
  const double pan = angle_deg(ctx.require(kPan), "pan", params_.max_pan_deg, ctx.frame_index());
  const double tilt = angle_deg(ctx.require(kTilt), "tilt", params_.max_tilt_deg, ctx.frame_index());
  RigidTransform t = head_camera_to_head(tilt * M_PI / 180.0, pan * M_PI / 180.0,
                                         {params_.offset_m[0], params_.offset_m[1], params_.offset_m[2]});
  t.from_frame = params_.camera_frame;
  t.to_frame = params_.head_frame;
  ctx.put(kTransform, std::move(t));
  ++transforms_;
  max_pan_deg_ = std::max(max_pan_deg_, std::abs(pan));
  max_tilt_deg_ = std::max(max_tilt_deg_, std::abs(tilt));
}

Metrics HeadTransform::metrics() const {
  Metrics m;
  m.values["transforms_count"] = static_cast<double>(transforms_);
  m.values["max_abs_pan_deg"] = max_pan_deg_;
  m.values["max_abs_tilt_deg"] = max_tilt_deg_;
  return m;
}

}  // namespace visionpipe::geometry
