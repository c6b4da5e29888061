#include "odometry_fusion.hpp"

#include <algorithm>
#include <cmath>

#include "targets.hpp"

namespace visionpipe::geometry {

void OdometryFusion::Params::declare(ParamBinder<Params>& b) {
  b.field("target_frame", &Params::target_frame, "the frame of the fixes and of the output (the room, z up)")
      .required().check(checks::non_empty());
  b.field("fix_id", &Params::fix_id, "id of the fix point to use; -1 = the first point of each packet")
      .range(-1, 1 << 20);
  b.field("id", &Params::id, "id of the output point").range(-(1 << 20), 1 << 20);
  b.field("window", &Params::window, "the last this many fixes are fitted (older ones carry more drift)").range(1, 10000);
  b.field("min_spread_m", &Params::min_spread_m,
          "the heading offset is fitted once the window's odometry positions spread this far (RMS from their centre)")
      .unit("m").range(0.001, 1000);
  b.field("history_s", &Params::history_s, "odometry kept to place late fixes; older fixes are dropped")
      .unit("s").range(0.01, 3600);
}

void OdometryFusion::open(const OpenContext&) {
  history_.clear();
  fit_from_.clear();
  fit_to_.clear();
  correction_ = {};
  fix_z_.reset();
  last_fix_ns_ = 0;
  odometry_frames_.clear();
  frames_ = positions_ = fixes_used_ = fixes_too_old_ = 0;
  longest_gap_s_ = 0;
}

std::optional<cv::Vec2d> OdometryFusion::odometry_at(std::int64_t t) const {
  if (history_.empty() || t < history_.front().timestamp_ns || t > history_.back().timestamp_ns) return std::nullopt;
  const auto after = std::lower_bound(history_.begin(), history_.end(), t,
                                      [](const OdometrySample& s, std::int64_t v) { return s.timestamp_ns < v; });
  if (after->timestamp_ns == t || after == history_.begin()) return after->position;
  const auto before = std::prev(after);
  const double w = static_cast<double>(t - before->timestamp_ns) / static_cast<double>(after->timestamp_ns - before->timestamp_ns);
  return before->position * (1 - w) + after->position * w;
}

void OdometryFusion::add_fix(const cv::Vec2d& odometry, const cv::Point3d& fix) {
  fit_from_.push_back(odometry);
  fit_to_.push_back({fix.x, fix.y});
  while (fit_from_.size() > static_cast<size_t>(params_.window)) {
    fit_from_.pop_front();
    fit_to_.pop_front();
  }
  // The spread of the window's odometry positions: RMS distance from their centre.
  cv::Vec2d mean(0, 0);
  for (const auto& p : fit_from_) mean += p;
  mean *= 1.0 / static_cast<double>(fit_from_.size());
  double spread = 0;
  for (const auto& p : fit_from_) spread += (p - mean).dot(p - mean);
  spread = std::sqrt(spread / static_cast<double>(fit_from_.size()));
  const bool fit_rotation = fit_from_.size() >= 2 && spread >= params_.min_spread_m;
  if (fit_rotation) correction_.angle = fit_planar(fit_from_, fit_to_, true, 0).angle;
  // The shift puts the newest odometry position on the newest fix: between fixes the odometry
  // drifts by millimetres, over the window by centimetres (its scale error), which the heading
  // averages out and the position must not carry.
  correction_ = fit_planar({fit_from_.back()}, {fit_to_.back()}, false, correction_.angle);
  fix_z_ = fix.z;
  ++fixes_used_;
}

void OdometryFusion::process(ProcessContext& ctx) {
  const RigidTransform& odometry = ctx.require(kOdometry);
  const std::int64_t now = ctx.timestamp_ns();
  const std::string frames = odometry.from_frame + " -> " + odometry.to_frame;
  if (odometry_frames_.empty()) odometry_frames_ = frames;
  if (frames != odometry_frames_)
    VP_THROW("frame " << ctx.frame_index() << ": the odometry pose is " << frames << " but was " << odometry_frames_
                      << " until now; one odometry stream per node");
  history_.push_back({now, {odometry.translation[0], odometry.translation[1]}});
  while (!history_.empty() && now - history_.front().timestamp_ns > static_cast<std::int64_t>(params_.history_s * 1e9))
    history_.pop_front();

  for (const Packet& packet : ctx.packets(kFixes.name)) {
    if (packet.empty()) continue;
    const Points3D& fixes = *packet.as<Points3D>();
    if (fixes.points.empty()) continue;
    if (fixes.frame != params_.target_frame)
      VP_THROW("frame " << ctx.frame_index() << ": the fixes are in frame '" << fixes.frame << "' but target_frame is '"
                        << params_.target_frame << "' (move them with geometry.transform)");
    const cv::Point3d* fix = point_with_id(fixes, params_.fix_id);
    if (!fix) continue;
    const auto at = odometry_at(packet.timestamp_ns());
    if (!at) {
      ++fixes_too_old_;
      continue;
    }
    add_fix(*at, *fix);
    last_fix_ns_ = std::max(last_fix_ns_, packet.timestamp_ns());
  }
  ++frames_;
  if (!fix_z_) return;  // no fix yet: where the odometry started is unknown
  longest_gap_s_ = std::max(longest_gap_s_, static_cast<double>(now - last_fix_ns_) * 1e-9);
  const cv::Vec2d p = correction_.apply({odometry.translation[0], odometry.translation[1]});
  Points3D position;
  position.frame = params_.target_frame;
  position.points.push_back({p[0], p[1], *fix_z_});
  position.ids.push_back(params_.id);
  ctx.put(kPosition, std::move(position));
  RigidTransform pose;
  pose.from_frame = odometry.from_frame;
  pose.to_frame = params_.target_frame;
  const double c = std::cos(correction_.angle), s = std::sin(correction_.angle);
  pose.rotation = cv::Matx33d(c, -s, 0, s, c, 0, 0, 0, 1) * odometry.rotation;
  pose.translation = {p[0], p[1], odometry.translation[2]};
  ctx.put(kPose, std::move(pose));
  ++positions_;
}

Metrics OdometryFusion::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["positions_count"] = static_cast<double>(positions_);
  m.values["fixes_used_count"] = static_cast<double>(fixes_used_);
  m.values["fixes_too_old_count"] = static_cast<double>(fixes_too_old_);
  m.values["longest_gap_s"] = longest_gap_s_;
  m.values["heading_offset_deg"] = correction_.angle * 180 / M_PI;
  return m;
}

}  // namespace visionpipe::geometry
