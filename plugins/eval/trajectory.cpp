#include "trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace visionpipe::eval {

namespace {

constexpr double kDegreesPerRadian = 180.0 / M_PI;
constexpr int kPosesToFitRigidMotion = 3;  // fewer leave the rotation undetermined

// atan2 of sine and cosine, not acos of the trace: exact to rounding near 0 (acos loses half the digits).
double rotation_angle(const cv::Matx33d& r) {
  const double sine = 0.5 * cv::norm(cv::Vec3d(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1)));
  return std::atan2(sine, (r(0, 0) + r(1, 1) + r(2, 2) - 1.0) / 2.0);
}

// The estimate as the alignment moves it: positions scaled, rotated and shifted, orientations rotated.
RigidTransform aligned(const RigidTransform& pose, const Trajectory::Similarity& s) {
  RigidTransform out = pose;
  out.rotation = s.rotation * pose.rotation;
  out.translation = s.scale * (s.rotation * pose.translation) + s.translation;
  return out;
}

struct Statistics {
  double rmse = 0, mean = 0, median = 0, std = 0, min = 0, max = 0;
};

Statistics statistics_of(std::vector<double> values) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (values.empty()) return {nan, nan, nan, nan, nan, nan};
  Statistics s;
  const double n = static_cast<double>(values.size());
  double sum = 0, sum_sq = 0;
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  // Population variance from the mean of squares; clamped at 0 against rounding.
  s.std = std::sqrt(std::max(0.0, sum_sq / n - s.mean * s.mean));
  std::sort(values.begin(), values.end());
  const size_t mid = values.size() / 2;
  s.median = values.size() % 2 == 1 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
  s.min = values.front();
  s.max = values.back();
  return s;
}

}  // namespace

void Trajectory::Params::declare(ParamBinder<Params>& b) {
  b.field("alignment", &Params::alignment,
          "how the estimate is aligned to the truth before scoring: none, se3 (rotation + translation), "
          "sim3 (with scale), scale (scale only); Umeyama least squares")
      .choices({"none", "se3", "sim3", "scale"});
  b.field("align_frames", &Params::align_frames, "fit the alignment on the first N matched poses; 0 = all")
      .min(0);
  b.field("delta", &Params::delta, "RPE: distance between the two poses of a pair, in matched poses")
      .range(1, 1000000);
  b.field("output_path", &Params::output_path, "per-pose CSV of positions and errors; empty = none")
      .output_path();
}

Trajectory::Similarity Trajectory::fit_alignment(const std::vector<cv::Vec3d>& from,
                                                 const std::vector<cv::Vec3d>& to, const std::string& alignment) {
  Similarity s;
  if (alignment == "none") return s;
  if (from.size() != to.size()) VP_THROW("alignment: " << from.size() << " estimated and " << to.size() << " true positions");
  if (from.size() < static_cast<size_t>(kPosesToFitRigidMotion))
    VP_THROW("alignment " << alignment << " needs at least " << kPosesToFitRigidMotion << " matched poses to fit on, got "
                          << from.size() << " (use alignment: none, or match more poses)");
  Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(from.size())), dst(3, static_cast<Eigen::Index>(to.size()));
  for (size_t i = 0; i < from.size(); ++i) {
    const auto col = static_cast<Eigen::Index>(i);
    src.col(col) << from[i][0], from[i][1], from[i][2];
    dst.col(col) << to[i][0], to[i][1], to[i][2];
  }
  const bool with_scale = alignment == "sim3" || alignment == "scale";
  if (with_scale) {
    const double spread = (src.colwise() - src.rowwise().mean()).squaredNorm();
    if (!(spread > 0))
      VP_THROW("alignment " << alignment << ": the estimated positions are all the same point, so they have no scale");
  }
  const Eigen::Matrix4d t = Eigen::umeyama(src, dst, with_scale);
  const Eigen::Matrix3d sr = t.topLeftCorner<3, 3>();
  // umeyama returns scale * rotation; the rotation's columns have unit length.
  const double scale = with_scale ? sr.col(0).norm() : 1.0;
  s.scale = scale;
  if (alignment == "scale") return s;
  const Eigen::Matrix3d r = sr / scale;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) s.rotation(i, j) = r(i, j);
    s.translation[i] = t(i, 3);
  }
  return s;
}

void Trajectory::open(const OpenContext& ctx) {
  if (!params_.output_path.empty()) refuse_run_report_path(params_.output_path, ctx.output_dir());
  samples_.clear();
  scored_.clear();
}

void Trajectory::process(ProcessContext& ctx) {
  samples_.push_back({ctx.frame_index(), ctx.timestamp_ns(), ctx.require(kEstimate), ctx.require(kTruth)});
}

void Trajectory::close() {
  scored_.clear();
  scale_ = 1.0;
  if (samples_.empty()) return;
  size_t fit_count = samples_.size();
  if (params_.align_frames > 0) fit_count = std::min(fit_count, static_cast<size_t>(params_.align_frames));
  std::vector<cv::Vec3d> estimated, truth;
  for (size_t i = 0; i < fit_count; ++i) {
    estimated.push_back(samples_[i].estimate.translation);
    truth.push_back(samples_[i].truth.translation);
  }
  const Similarity alignment = fit_alignment(estimated, truth, params_.alignment);
  scale_ = alignment.scale;

  std::vector<RigidTransform> poses;
  poses.reserve(samples_.size());
  for (const Sample& sample : samples_) {
    poses.push_back(aligned(sample.estimate, alignment));
    const RigidTransform& pose = poses.back();
    const cv::Vec3d up_estimated = pose.rotation.t() * cv::Vec3d(0, 0, 1);
    const cv::Vec3d up_true = sample.truth.rotation.t() * cv::Vec3d(0, 0, 1);
    const double tilt = std::atan2(cv::norm(up_estimated.cross(up_true)), up_estimated.dot(up_true));
    scored_.push_back({pose.translation, cv::norm(pose.translation - sample.truth.translation),
                       rotation_angle(sample.truth.rotation.t() * pose.rotation) * kDegreesPerRadian,
                       tilt * kDegreesPerRadian});
  }
  const size_t delta = static_cast<size_t>(params_.delta);
  for (size_t i = 0; i + delta < samples_.size(); ++i) {
    const RigidTransform estimated_motion = poses[i].inverse().compose(poses[i + delta]);
    const RigidTransform true_motion = samples_[i].truth.inverse().compose(samples_[i + delta].truth);
    // Frame names are the estimate's and the truth's own; the error relates the two motions.
    RigidTransform true_inverse = true_motion.inverse();
    true_inverse.from_frame.clear();
    RigidTransform error = true_inverse.compose(estimated_motion);
    scored_[i].rpe_trans_m = cv::norm(error.translation);
    scored_[i].rpe_rot_deg = rotation_angle(error.rotation) * kDegreesPerRadian;
  }
  if (!params_.output_path.empty()) write_file_atomically(params_.output_path, csv());
}

std::string Trajectory::csv() const {
  std::string out =
      "frame_index,timestamp_ns,x_m,y_m,z_m,truth_x_m,truth_y_m,truth_z_m,ate_m,ate_rot_deg,tilt_deg,rpe_trans_m,"
      "rpe_rot_deg\n";
  const auto optional_number = [](double v) { return std::isnan(v) ? std::string() : format_number(v); };
  for (size_t i = 0; i < samples_.size(); ++i) {
    const Sample& sample = samples_[i];
    const Scored& scored = scored_[i];
    out += std::to_string(sample.frame) + ',' + std::to_string(sample.timestamp_ns);
    for (int k = 0; k < 3; ++k) out += ',' + format_number(scored.aligned_position[k]);
    for (int k = 0; k < 3; ++k) out += ',' + format_number(sample.truth.translation[k]);
    out += ',' + format_number(scored.ate_m) + ',' + format_number(scored.ate_rot_deg) + ',' +
           format_number(scored.tilt_deg) + ',' + optional_number(scored.rpe_trans_m) + ',' +
           optional_number(scored.rpe_rot_deg) + '\n';
  }
  return out;
}

Metrics Trajectory::metrics() const {
  Metrics out;
  auto& v = out.values;
  std::vector<double> ate, ate_rot, tilt, rpe_trans, rpe_rot;
  for (const Scored& s : scored_) {
    ate.push_back(s.ate_m);
    ate_rot.push_back(s.ate_rot_deg);
    tilt.push_back(s.tilt_deg);
    if (!std::isnan(s.rpe_trans_m)) {
      rpe_trans.push_back(s.rpe_trans_m);
      rpe_rot.push_back(s.rpe_rot_deg);
    }
  }
  v["matched_count"] = static_cast<double>(samples_.size());
  v["rpe_pairs_count"] = static_cast<double>(rpe_trans.size());
  v["alignment_scale"] = samples_.empty() ? std::numeric_limits<double>::quiet_NaN() : scale_;
  const Statistics a = statistics_of(ate);
  v["ate_rmse_m"] = a.rmse;
  v["ate_mean_m"] = a.mean;
  v["ate_median_m"] = a.median;
  v["ate_std_m"] = a.std;
  v["ate_min_m"] = a.min;
  v["ate_max_m"] = a.max;
  const Statistics ar = statistics_of(ate_rot);
  v["ate_rot_rmse_deg"] = ar.rmse;
  v["ate_rot_max_deg"] = ar.max;
  const Statistics tl = statistics_of(tilt);
  v["tilt_rmse_deg"] = tl.rmse;
  v["tilt_max_deg"] = tl.max;
  const Statistics t = statistics_of(rpe_trans);
  v["rpe_trans_rmse_m"] = t.rmse;
  v["rpe_trans_mean_m"] = t.mean;
  v["rpe_trans_max_m"] = t.max;
  const Statistics r = statistics_of(rpe_rot);
  v["rpe_rot_rmse_deg"] = r.rmse;
  v["rpe_rot_mean_deg"] = r.mean;
  v["rpe_rot_max_deg"] = r.max;
  return out;
}

}  // namespace visionpipe::eval
