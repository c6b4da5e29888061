#include "position.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <visionpipe/common/mahalanobis.hpp>

namespace visionpipe::eval {

namespace {

constexpr double kMillimetresPerMetre = 1000.0;

struct IndexedPoint {
  cv::Point3d point;
  size_t index = 0;  // in the packet
};

// id -> point of one packet; ids must be one per point and unique.
std::map<int, IndexedPoint> by_id(const Points3D& points, const char* which, std::uint64_t frame) {
  if (points.ids.size() != points.points.size())
    VP_THROW("frame " << frame << ": the " << which << " has " << points.points.size() << " points but "
                      << points.ids.size() << " ids; match: id needs one id per point (or use match: index)");
  std::map<int, IndexedPoint> out;
  for (size_t i = 0; i < points.points.size(); ++i) {
    if (!out.emplace(points.ids[i], IndexedPoint{points.points[i], i}).second)
      VP_THROW("frame " << frame << ": the " << which << " has id " << points.ids[i] << " twice");
  }
  return out;
}

}  // namespace

void Position::Params::declare(ParamBinder<Params>& b) {
  b.field("match", &Params::match, "pair estimates with truths by id, or by position in the lists")
      .choices({"id", "index"});
  b.field("require_same_frame", &Params::require_same_frame,
          "fail when a packet names no frame or the two name different frames");
  b.field("truth_ids", &Params::truth_ids, "evaluate only these truth ids; empty = all").min(0);
  b.field("log_each_frame", &Params::log_each_frame, "log each frame's error and the running mean error");
  b.field("per_frame_limit", &Params::per_frame_limit, "frames that get their own final frame<k>_error_mm metric")
      .range(0, 100000);
  b.field("success_limit_mm", &Params::success_limit_mm,
          "an error within this is a success (within_limit_pct, success metrics); 0 = no such metrics")
      .unit("mm").range(0, 1e9);
}

std::vector<Position::Match> Position::match_frame(const Points3D& estimate, const Points3D& truth,
                                                   std::uint64_t frame, size_t* missed, size_t* extra) const {
  std::vector<Match> out;
  size_t missed_count = 0, extra_count = 0;
  // The estimate's covariance (when it carries one) gives the error's NEES, e^T S^-1 e.
  const bool with_covariance = !estimate.covariance.empty() && estimate.covariance.size() == estimate.points.size();
  const auto add = [&](int id, const cv::Point3d& e, const cv::Point3d& t, size_t estimate_index) {
    const cv::Point3d d = (e - t) * kMillimetresPerMetre;
    Match match{frame, id, cv::Vec3d(d.x, d.y, d.z)};
    match.distance_error_mm = (cv::norm(cv::Vec3d(e.x, e.y, e.z)) - cv::norm(cv::Vec3d(t.x, t.y, t.z))) * kMillimetresPerMetre;
    if (with_covariance) {
      const cv::Vec3d metres = match.error_mm * (1.0 / kMillimetresPerMetre);
      const cv::Matx33d& covariance = estimate.covariance[estimate_index];
      match.nees = common::mahalanobis_squared(metres, covariance);  // NaN for a singular covariance: not scored
    }
    out.push_back(match);
  };
  if (params_.match == "index") {
    const size_t n = std::min(estimate.points.size(), truth.points.size());
    for (size_t i = 0; i < n; ++i) add(static_cast<int>(i), estimate.points[i], truth.points[i], i);
    missed_count = truth.points.size() - n;
    extra_count = estimate.points.size() - n;
  } else {
    const auto est = by_id(estimate, "estimate", frame);
    const auto tru = by_id(truth, "truth", frame);
    for (const auto& [id, t] : tru) {
      auto it = est.find(id);
      if (it == est.end()) ++missed_count;
      else add(id, it->second.point, t.point, it->second.index);
    }
    for (const auto& [id, e] : est)
      if (!tru.count(id)) ++extra_count;
  }
  if (missed) *missed = missed_count;
  if (extra) *extra = extra_count;
  return out;
}

Points3D Position::selected(const Points3D& truth, std::uint64_t frame) const {
  if (truth.ids.size() != truth.points.size())
    VP_THROW("frame " << frame << ": truth_ids is set but the truth has " << truth.points.size() << " points and "
                      << truth.ids.size() << " ids");
  Points3D out;
  out.frame = truth.frame;
  for (size_t i = 0; i < truth.points.size(); ++i) {
    if (std::find(params_.truth_ids.begin(), params_.truth_ids.end(), truth.ids[i]) == params_.truth_ids.end())
      continue;
    out.points.push_back(truth.points[i]);
    out.ids.push_back(truth.ids[i]);
  }
  return out;
}

void Position::process(ProcessContext& ctx) {
  const Points3D& estimate = ctx.require(kEstimate);
  const Points3D& truth = ctx.require(kTruth);
  const std::uint64_t frame = ctx.frame_index();
  if (params_.require_same_frame && (estimate.frame.empty() || truth.frame.empty()))
    VP_THROW("frame " << frame << ": the " << (estimate.frame.empty() ? "estimate" : "truth")
                      << " names no coordinate frame (estimate '" << estimate.frame << "', truth '" << truth.frame
                      << "'), so the two cannot be checked to be alike (require_same_frame)");
  if (params_.require_same_frame && estimate.frame != truth.frame)
    VP_THROW("frame " << frame << ": the estimate is in frame '" << estimate.frame << "' but the truth in '"
                      << truth.frame << "': move one into the other's frame with geometry.transform "
                      << "(require_same_frame)");
  size_t missed = 0, extra = 0;
  const std::vector<Match> matches =
      match_frame(estimate, params_.truth_ids.empty() ? truth : selected(truth, frame), frame, &missed, &extra);
  ++frames_;
  missed_ += missed;
  extra_ += extra;
  matches_.insert(matches_.end(), matches.begin(), matches.end());
  for (const Match& match : matches) error_sum_mm_ += cv::norm(match.error_mm);

  Metrics m;
  m.values["matched_count"] = static_cast<double>(matches.size());
  m.values["missed_count"] = static_cast<double>(missed);
  m.values["extra_count"] = static_cast<double>(extra);
  if (!matches.empty()) {
    double euclidean = 0;
    cv::Vec3d axes(0, 0, 0);
    for (const Match& match : matches) {
      euclidean += cv::norm(match.error_mm);
      axes += match.error_mm;
    }
    const double n = static_cast<double>(matches.size());
    m.values["error_mm"] = euclidean / n;
    m.values["error_x_mm"] = axes[0] / n;
    m.values["error_y_mm"] = axes[1] / n;
    m.values["error_z_mm"] = axes[2] / n;
  }
  if (params_.log_each_frame) {
    std::ostringstream line;
    line << std::fixed << std::setprecision(3);  // the log line already names the frame
    if (matches.empty()) {
      line << "no estimate for " << missed << " target(s)";
    } else {
      line << "error " << m.values["error_mm"] << " mm (x " << m.values["error_x_mm"] << ", y "
           << m.values["error_y_mm"] << ", z " << m.values["error_z_mm"] << ")";
    }
    if (!matches_.empty())
      line << "; mean " << error_sum_mm_ / static_cast<double>(matches_.size()) << " mm over " << matches_.size();
    ctx.log(LogLevel::kInfo, line.str());
  }
  ctx.put(kMetrics, std::move(m));
}

Metrics Position::metrics() const {
  Metrics out;
  auto& v = out.values;
  v["frames_count"] = static_cast<double>(frames_);
  v["matched_count"] = static_cast<double>(matches_.size());
  v["missed_count"] = static_cast<double>(missed_);
  v["extra_count"] = static_cast<double>(extra_);
  if (matches_.empty()) {
    // Nothing was scored: each error statistic is present but has no value (NaN, null in
    // metrics.json), so a run that matched nothing never reads as a zero error.
    const double none = std::numeric_limits<double>::quiet_NaN();
    for (const char* name : {"mean_error_mm", "rmse_mm", "max_error_mm", "min_error_mm", "std_error_mm", "last_error_mm",
                             "mean_nees", "nees_within_95_pct", "rmse_distance_m", "mean_distance_error_mm"})
      v[name] = none;
    v["nees_count"] = 0;
    if (params_.success_limit_mm > 0) {
      v["within_limit_pct"] = none;
      v["success"] = 0;  // nothing scored is a failure, not an unknown
    }
    for (const char* axis : {"x", "y", "z"})
      for (const char* stat : {"mean_error_", "mean_abs_error_", "max_abs_error_", "std_error_", "rmse_"})
        v[std::string(stat) + axis + "_mm"] = none;
    return out;
  }

  const double n = static_cast<double>(matches_.size());
  double sum = 0, sum_sq = 0, max_error = 0, min_error = std::numeric_limits<double>::infinity();
  cv::Vec3d axis_sum(0, 0, 0), axis_abs_sum(0, 0, 0), axis_sq(0, 0, 0), axis_max(0, 0, 0);
  for (const Match& match : matches_) {
    const double e = cv::norm(match.error_mm);
    sum += e;
    sum_sq += e * e;
    max_error = std::max(max_error, e);
    min_error = std::min(min_error, e);
    for (int k = 0; k < 3; ++k) {
      axis_sum[k] += match.error_mm[k];
      axis_abs_sum[k] += std::abs(match.error_mm[k]);
      axis_sq[k] += match.error_mm[k] * match.error_mm[k];
      axis_max[k] = std::max(axis_max[k], std::abs(match.error_mm[k]));
    }
  }
  const double mean = sum / n;
  v["mean_error_mm"] = mean;
  v["rmse_mm"] = std::sqrt(sum_sq / n);
  v["max_error_mm"] = max_error;
  v["min_error_mm"] = min_error;
  // Population variance from the mean of squares; clamped at 0 against rounding.
  v["std_error_mm"] = std::sqrt(std::max(0.0, sum_sq / n - mean * mean));
  static constexpr const char* kAxes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const std::string a = kAxes[k];
    const double axis_mean = axis_sum[k] / n;
    v["mean_error_" + a + "_mm"] = axis_mean;
    v["mean_abs_error_" + a + "_mm"] = axis_abs_sum[k] / n;
    v["max_abs_error_" + a + "_mm"] = axis_max[k];
    v["std_error_" + a + "_mm"] = std::sqrt(std::max(0.0, axis_sq[k] / n - axis_mean * axis_mean));
    v["rmse_" + a + "_mm"] = std::sqrt(axis_sq[k] / n);
  }

  double distance_sum = 0, distance_sq = 0;
  for (const Match& match : matches_) {
    distance_sum += match.distance_error_mm;
    distance_sq += match.distance_error_mm * match.distance_error_mm;
  }
  v["rmse_distance_m"] = std::sqrt(distance_sq / n) / kMillimetresPerMetre;
  v["mean_distance_error_mm"] = distance_sum / n;

  // Consistency of the estimates' covariance: a 3-D Gaussian error has a mean NEES of 3, and 95 %
  // of its NEES values below 7.815 (chi-square, 3 degrees of freedom).
  constexpr double kChiSquare3Dof95 = 7.815;
  double nees_sum = 0, nees_n = 0, nees_within = 0;
  for (const Match& match : matches_)
    if (!std::isnan(match.nees)) {
      nees_sum += match.nees;
      ++nees_n;
      if (match.nees <= kChiSquare3Dof95) ++nees_within;
    }
  v["nees_count"] = nees_n;
  v["mean_nees"] = nees_n > 0 ? nees_sum / nees_n : std::numeric_limits<double>::quiet_NaN();
  v["nees_within_95_pct"] = nees_n > 0 ? 100.0 * nees_within / nees_n : std::numeric_limits<double>::quiet_NaN();

  const std::uint64_t last_frame = matches_.back().frame;
  double last_sum = 0, last_n = 0;
  for (auto it = matches_.rbegin(); it != matches_.rend() && it->frame == last_frame; ++it, ++last_n)
    last_sum += cv::norm(it->error_mm);
  v["last_error_mm"] = last_sum / last_n;
  if (params_.success_limit_mm > 0) {
    const double within = static_cast<double>(std::count_if(matches_.begin(), matches_.end(), [&](const Match& m) {
      return cv::norm(m.error_mm) <= params_.success_limit_mm;
    }));
    v["within_limit_pct"] = 100.0 * within / n;
    v["success"] = (within == n && missed_ == 0) ? 1.0 : 0.0;
  }

  // Per-frame errors for the first frames (the paper's per-position table).
  std::map<std::uint64_t, std::vector<const Match*>> per_frame;
  for (const Match& match : matches_) per_frame[match.frame].push_back(&match);
  size_t listed = 0;
  for (const auto& [frame, list] : per_frame) {
    if (listed++ >= static_cast<size_t>(params_.per_frame_limit)) break;
    for (const Match* match : list) {
      const std::string name = list.size() == 1 ? "frame" + std::to_string(frame) + "_error_mm"
                                                : "frame" + std::to_string(frame) + "_id" +
                                                      std::to_string(match->id) + "_error_mm";
      v[name] = cv::norm(match->error_mm);
    }
  }
  return out;
}

}  // namespace visionpipe::eval
