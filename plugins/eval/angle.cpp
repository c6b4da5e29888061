#include "angle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace visionpipe::eval {

namespace {
constexpr double kDegPerRad = 180.0 / M_PI;
}

void AngleEval::Params::declare(ParamBinder<Params>& b) {
  b.field("period_deg", &Params::period_deg,
          "angles compared modulo this: 90 for a rectangle's edges, 180 for a line, 360 for a heading")
      .unit("deg").range(1e-3, 360);
  b.field("truth_offset_deg", &Params::truth_offset_deg,
          "added to the truth's yaw (when the estimate measures another axis of the object than its x)")
      .unit("deg").range(-360, 360);
  b.field("frame", &Params::frame, "the frame the truth must be expressed in (its to_frame); empty = any");
  b.field("max_tilt_deg", &Params::max_tilt_deg, "a truth whose z axis leans more than this from the frame's is refused")
      .unit("deg").range(0, 90);
}

double AngleEval::wrapped_error_deg(double estimate_deg, double truth_deg, double period_deg) {
  const double r = std::fmod(estimate_deg - truth_deg + period_deg / 2, period_deg);
  return (r < 0 ? r + period_deg : r) - period_deg / 2;
}

void AngleEval::process(ProcessContext& ctx) {
  const RigidTransform& truth = ctx.require(kTruth);
  const std::uint64_t frame = ctx.frame_index();
  if (!params_.frame.empty() && truth.to_frame != params_.frame)
    VP_THROW("frame " << frame << ": the truth is the pose of '" << truth.from_frame << "' in frame '" << truth.to_frame
                      << "', but the angle is scored in frame '" << params_.frame << "' (parameter frame)");
  const double tilt_deg = std::acos(std::clamp(truth.rotation(2, 2), -1.0, 1.0)) * kDegPerRad;
  if (tilt_deg > params_.max_tilt_deg)
    VP_THROW("frame " << frame << ": '" << truth.from_frame << "' leans " << tilt_deg << " deg from the vertical of '"
                      << truth.to_frame << "' (max_tilt_deg " << params_.max_tilt_deg << "): an angle about z does not describe it");
  ++frames_;
  Metrics m;
  const auto estimate = ctx.get(kEstimate);
  if (!estimate) {
    ++missed_;
    m.values["matched_count"] = 0;
    ctx.put(kMetrics, std::move(m));
    return;
  }
  if (!estimate->unit.empty() && estimate->unit != "deg")
    VP_THROW("frame " << frame << ": the estimate is in '" << estimate->unit << "', eval.angle scores degrees (unit deg)");
  const double truth_deg = std::atan2(truth.rotation(1, 0), truth.rotation(0, 0)) * kDegPerRad + params_.truth_offset_deg;
  const double error = wrapped_error_deg(estimate->value, truth_deg, params_.period_deg);
  errors_deg_.push_back(error);
  m.values["matched_count"] = 1;
  m.values["error_deg"] = error;
  ctx.put(kMetrics, std::move(m));
}

Metrics AngleEval::metrics() const {
  Metrics out;
  auto& v = out.values;
  v["frames_count"] = static_cast<double>(frames_);
  v["matched_count"] = static_cast<double>(errors_deg_.size());
  v["missed_count"] = static_cast<double>(missed_);
  if (errors_deg_.empty()) {
    // Nothing scored: no value rather than a zero error.
    for (const char* name : {"mean_error_deg", "max_error_deg", "rmse_deg", "mean_signed_error_deg"})
      v[name] = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  double abs_sum = 0, sum = 0, sq = 0, max_error = 0;
  for (double e : errors_deg_) {
    abs_sum += std::abs(e);
    sum += e;
    sq += e * e;
    max_error = std::max(max_error, std::abs(e));
  }
  const double n = static_cast<double>(errors_deg_.size());
  v["mean_error_deg"] = abs_sum / n;
  v["max_error_deg"] = max_error;
  v["rmse_deg"] = std::sqrt(sq / n);
  v["mean_signed_error_deg"] = sum / n;
  return out;
}

}  // namespace visionpipe::eval
