#include "multi_view.hpp"

#include <algorithm>
#include <cmath>

#include <visionpipe/common/mahalanobis.hpp>

namespace visionpipe::fusion {

namespace {

using common::mahalanobis_squared;

// The measurement matrix H: a track's state is position then velocity; a measurement its position.
cv::Matx<double, 3, 6> position_rows() {
  cv::Matx<double, 3, 6> h = cv::Matx<double, 3, 6>::zeros();
  for (int k = 0; k < 3; ++k) h(k, k) = 1;
  return h;
}

cv::Vec3d position_of(const MultiView::Track& t) { return {t.state[0], t.state[1], t.state[2]}; }
cv::Matx33d position_covariance(const MultiView::Track& t) { return t.covariance.get_minor<3, 3>(0, 0); }

}  // namespace

void MultiView::Params::declare(ParamBinder<Params>& b) {
  b.field("frame", &Params::frame, "the frame every view's points arrive in (the robot's body)")
      .check(checks::non_empty())
      .frame_name();
  b.field("gate_chi2", &Params::gate_chi2,
          "largest Mahalanobis distance squared of one target's two measurements (11.34: 99 % in 3-D)")
      .range(0.01, 1e6);
  b.field("measurement_sigma_m", &Params::measurement_sigma_m, "standard deviation of a point that carries no covariance")
      .range(1e-6, 100)
      .unit("m");
  b.field("accel_sigma_mps2", &Params::accel_sigma_mps2, "the target's white acceleration noise (the tracker's process noise)")
      .range(0, 1000)
      .unit("m/s^2");
  b.field("initial_speed_sigma_mps", &Params::initial_speed_sigma_mps, "a new track's velocity uncertainty (its velocity is 0)")
      .range(0, 1000)
      .unit("m/s");
  b.field("max_coast_s", &Params::max_coast_s, "a track with no measurement for longer is dropped").range(0, 1e6).unit("s");
  b.field("confirm_hits", &Params::confirm_hits, "updates before a track is output").range(1, 1000);
}

Contract MultiView::contract() {
  return Contract{}
      .input(kMeasurements)
      .output(kFused)
      .output(kTracks)
      .metric("calls_count", "count", MetricGoal::kNone, "calls")
      .metric("measurements_count", "count", MetricGoal::kNone, "points received from all views")
      .metric("merged_count", "count", MetricGoal::kNone, "points fused with another view's point of the same target")
      .metric("fused_count", "count", MetricGoal::kNone, "fused measurements (one per target per call)")
      .metric("tracks_started_count", "count", MetricGoal::kNone, "tracks started")
      .metric("coasted_count", "count", MetricGoal::kNone, "track-calls without a measurement, the track kept (predicted through)")
      .metric("longest_coast_s", "s", MetricGoal::kNone, "longest time a kept track ran on its prediction (at most max_coast_s)");
}

std::vector<MultiView::Measurement> MultiView::fuse_views(const std::vector<Measurement>& all) {
  // Greedy clusters: each point joins the nearest cluster within the gate that has no point of its
  // view yet (distance to the cluster's fused estimate), else starts one.
  struct Cluster {
    cv::Matx33d information = cv::Matx33d::zeros();
    cv::Vec3d weighted = {0, 0, 0};
    std::vector<size_t> views;
    Measurement fused() const {
      Measurement m;
      m.covariance = information.inv();
      m.position = m.covariance * weighted;
      return m;
    }
  };
  std::vector<Cluster> clusters;
  for (const Measurement& m : all) {
    double best = params_.gate_chi2;
    Cluster* nearest = nullptr;
    for (Cluster& c : clusters) {
      if (std::find(c.views.begin(), c.views.end(), m.view) != c.views.end()) continue;
      const Measurement f = c.fused();
      const double d2 = mahalanobis_squared(m.position - f.position, m.covariance + f.covariance);
      if (d2 <= best) {
        best = d2;
        nearest = &c;
      }
    }
    if (!nearest) {
      clusters.emplace_back();
      nearest = &clusters.back();
    } else {
      ++merged_;
    }
    const cv::Matx33d information = m.covariance.inv();
    nearest->information += information;
    nearest->weighted += information * m.position;
    nearest->views.push_back(m.view);
  }
  std::vector<Measurement> out;
  for (const Cluster& c : clusters) out.push_back(c.fused());
  return out;
}

void MultiView::predict(Track& track, double dt) const {
  cv::Matx66d f = cv::Matx66d::eye();
  for (int k = 0; k < 3; ++k) f(k, k + 3) = dt;
  const double q = params_.accel_sigma_mps2 * params_.accel_sigma_mps2;
  cv::Matx66d noise = cv::Matx66d::zeros();
  for (int k = 0; k < 3; ++k) {
    noise(k, k) = q * dt * dt * dt * dt / 4;
    noise(k, k + 3) = noise(k + 3, k) = q * dt * dt * dt / 2;
    noise(k + 3, k + 3) = q * dt * dt;
  }
  track.state = f * track.state;
  track.covariance = f * track.covariance * f.t() + noise;
}

void MultiView::process(ProcessContext& ctx) {
  ++calls_;
  const std::int64_t now = ctx.timestamp_ns();
  if (started_ && now < last_ns_)
    VP_THROW("timestamp " << now << " ns is before the previous call's (" << last_ns_ << " ns): the tracker runs forward only");
  const double dt = started_ ? static_cast<double>(now - last_ns_) * 1e-9 : 0.0;
  started_ = true;
  last_ns_ = now;

  std::vector<Measurement> all;
  const auto views = ctx.batch(kMeasurements);
  const cv::Matx33d fallback = cv::Matx33d::eye() * (params_.measurement_sigma_m * params_.measurement_sigma_m);
  for (size_t v = 0; v < views.size(); ++v) {
    if (!views[v]) continue;
    const Points3D& p = *views[v];
    if (p.points.empty()) continue;
    if (p.frame != params_.frame)
      VP_THROW("measurements connection " << v << ": the points are in frame '" << p.frame << "', not '" << params_.frame
                                          << "' (move them with geometry.transform first)");
    if (!p.covariance.empty() && p.covariance.size() != p.points.size())
      VP_THROW("measurements connection " << v << ": " << p.covariance.size() << " covariances for " << p.points.size()
                                          << " points");
    for (size_t k = 0; k < p.points.size(); ++k) {
      const cv::Matx33d& c = k < p.covariance.size() ? p.covariance[k] : fallback;
      all.push_back({cv::Vec3d(p.points[k].x, p.points[k].y, p.points[k].z),
                     cv::determinant(c) > 0 ? c : fallback, v});
    }
  }
  measurements_ += all.size();
  const std::vector<Measurement> fused = fuse_views(all);
  fused_ += fused.size();

  for (Track& t : tracks_) predict(t, dt);
  // Assignment: smallest innovation distance first, one measurement per track.
  struct Pair {
    double d2;
    size_t track, measurement;
  };
  std::vector<Pair> pairs;
  for (size_t t = 0; t < tracks_.size(); ++t)
    for (size_t m = 0; m < fused.size(); ++m) {
      const double d2 = mahalanobis_squared(fused[m].position - position_of(tracks_[t]),
                                            position_covariance(tracks_[t]) + fused[m].covariance);
      if (d2 <= params_.gate_chi2) pairs.push_back({d2, t, m});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d2 < b.d2; });
  std::vector<int> track_of(fused.size(), -1);
  std::vector<bool> track_used(tracks_.size(), false);
  for (const Pair& p : pairs) {
    if (track_used[p.track] || track_of[p.measurement] >= 0) continue;
    track_used[p.track] = true;
    track_of[p.measurement] = static_cast<int>(p.track);
    Track& t = tracks_[p.track];
    // K = P H^T S^-1 (P H^T: P's first three columns), x += K (z - H x), P = (I - K H) P.
    const cv::Matx33d s = position_covariance(t) + fused[p.measurement].covariance;
    const cv::Matx<double, 6, 3> gain = t.covariance.get_minor<6, 3>(0, 0) * s.inv();
    t.state += gain * (fused[p.measurement].position - position_of(t));
    t.covariance = (cv::Matx66d::eye() - gain * position_rows()) * t.covariance;
    t.updated_ns = now;
    ++t.hits;
  }
  std::vector<int> fused_ids(fused.size());
  for (size_t m = 0; m < fused.size(); ++m) {
    if (track_of[m] >= 0) {
      fused_ids[m] = tracks_[static_cast<size_t>(track_of[m])].id;
      continue;
    }
    Track t;
    t.id = next_id_++;
    t.state = {fused[m].position[0], fused[m].position[1], fused[m].position[2], 0, 0, 0};
    // The measurement's covariance for the position, initial_speed_sigma_mps^2 for the velocity.
    const double v2 = params_.initial_speed_sigma_mps * params_.initial_speed_sigma_mps;
    t.covariance = position_rows().t() * fused[m].covariance * position_rows() +
                   cv::Matx66d::diag(cv::Vec6d(0, 0, 0, v2, v2, v2));
    t.updated_ns = now;
    t.hits = 1;
    fused_ids[m] = t.id;
    tracks_.push_back(t);
  }
  const auto max_coast_ns = static_cast<std::int64_t>(params_.max_coast_s * 1e9);
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& t) { return now - t.updated_ns > max_coast_ns; }),
                tracks_.end());
  for (const Track& t : tracks_)  // the ones kept without a measurement this call
    if (t.updated_ns != now) {
      ++coasted_;
      longest_coast_s_ = std::max(longest_coast_s_, static_cast<double>(now - t.updated_ns) * 1e-9);
    }

  Points3D fused_out, tracks_out;
  fused_out.frame = tracks_out.frame = params_.frame;
  for (size_t m = 0; m < fused.size(); ++m) {
    fused_out.points.emplace_back(fused[m].position[0], fused[m].position[1], fused[m].position[2]);
    fused_out.covariance.push_back(fused[m].covariance);
    fused_out.ids.push_back(fused_ids[m]);
  }
  for (const Track& t : tracks_) {
    if (t.hits < params_.confirm_hits) continue;
    tracks_out.points.emplace_back(t.state[0], t.state[1], t.state[2]);
    tracks_out.covariance.push_back(position_covariance(t));
    tracks_out.ids.push_back(t.id);
  }
  ctx.put(kFused, std::move(fused_out));
  ctx.put(kTracks, std::move(tracks_out));
}

Metrics MultiView::metrics() const {
  Metrics m;
  m.values["calls_count"] = static_cast<double>(calls_);
  m.values["measurements_count"] = static_cast<double>(measurements_);
  m.values["merged_count"] = static_cast<double>(merged_);
  m.values["fused_count"] = static_cast<double>(fused_);
  m.values["tracks_started_count"] = static_cast<double>(next_id_);
  m.values["coasted_count"] = static_cast<double>(coasted_);
  m.values["longest_coast_s"] = longest_coast_s_;
  return m;
}

}  // namespace visionpipe::fusion
