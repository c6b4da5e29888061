// Trajectory evaluation. Everything here feeds pixels, so it uses the deterministic det:: functions.
#include <algorithm>
#include <cmath>

#include "scene.hpp"

namespace visionpipe::sim {
namespace {

Vec3 lerp(const Vec3& a, const Vec3& b, double s) { return a + (b - a) * s; }

Pose pose_from(const Vec3& position, const Vec3& rpy) {
  return {rotation_from_rpy(rpy.x, rpy.y, rpy.z), position};
}

Pose evaluate_waypoints(const Trajectory& tr, double frame, double time_s) {
  const auto& w = tr.waypoints;
  if (w.size() == 1) return pose_from(w[0].position, w[0].rpy);
  const double key = tr.timed ? time_s : frame;
  if (key <= w.front().time_s) return pose_from(w.front().position, w.front().rpy);
  if (key >= w.back().time_s) return pose_from(w.back().position, w.back().rpy);
  // Linear in position and in roll/pitch/yaw between the two bracketing waypoints.
  const auto next = std::upper_bound(w.begin(), w.end(), key,
                                     [](double k, const Trajectory::Waypoint& p) { return k < p.time_s; });
  const auto prev = next - 1;
  const double span = next->time_s - prev->time_s;
  const double s = span > 0 ? (key - prev->time_s) / span : 0.0;
  return pose_from(lerp(prev->position, next->position, s), lerp(prev->rpy, next->rpy, s));
}

Pose evaluate_circle(const Trajectory& tr, double time_s) {
  const double angle = tr.start_angle + tr.angular_rate * time_s;
  const double c = det::cos(angle), s = det::sin(angle);
  const Vec3 position = tr.center + Vec3{c * tr.radius, s * tr.radius, 0};
  Mat3 heading;  // rotation about z so that x points as requested
  switch (tr.facing) {
    case Trajectory::Facing::kFixed: break;
    case Trajectory::Facing::kCenter: heading = {{-c, s, 0, -s, -c, 0, 0, 0, 1}}; break;
    case Trajectory::Facing::kOutward: heading = {{c, -s, 0, s, c, 0, 0, 0, 1}}; break;
    case Trajectory::Facing::kTangent: {
      const double dir = tr.angular_rate >= 0 ? 1.0 : -1.0;  // x along the motion
      heading = {{-s * dir, -c * dir, 0, c * dir, -s * dir, 0, 0, 0, 1}};
      break;
    }
  }
  return {heading * tr.pose.rotation, position};
}

Pose evaluate_random(const Trajectory& tr, double frame, std::uint64_t seed) {
  const auto whole = static_cast<std::int64_t>(std::floor(std::max(0.0, frame)));
  const std::uint64_t slot = static_cast<std::uint64_t>(whole / std::max(1, tr.hold_frames));
  const std::uint64_t key = det::hash(seed, tr.salt, slot);
  const auto u = [&](std::uint64_t axis) { return det::uniform(det::hash(key, axis)); };
  const Vec3 lo = tr.region_min, hi = tr.region_max;
  const Vec3 position{lo.x + (hi.x - lo.x) * u(0), lo.y + (hi.y - lo.y) * u(1),
                      lo.z + (hi.z - lo.z) * u(2)};
  const double yaw = tr.yaw_min + (tr.yaw_max - tr.yaw_min) * u(3);
  return {rotation_from_rpy(0, 0, yaw) * tr.pose.rotation, position};
}

}  // namespace

Pose evaluate(const Trajectory& tr, double frame, double fps, std::uint64_t seed) {
  const double time_s = frame / fps;
  Pose pose;
  switch (tr.kind) {
    case Trajectory::Kind::kStatic: pose = tr.pose; break;
    case Trajectory::Kind::kWaypoints: pose = evaluate_waypoints(tr, frame, time_s); break;
    case Trajectory::Kind::kCircle: pose = evaluate_circle(tr, time_s); break;
    case Trajectory::Kind::kRandom: pose = evaluate_random(tr, frame, seed); break;
    case Trajectory::Kind::kSequence: {
      // The active segment; past the end, the last one continues with its own local frames.
      double start = 0;
      const Trajectory::Segment* active = nullptr;
      for (const auto& segment : tr.segments) {
        if (frame < start + segment.frames) {
          active = &segment;
          break;
        }
        start += segment.frames;
      }
      if (active == nullptr) {
        active = &tr.segments.back();
        start -= active->frames;
      }
      pose = evaluate(*active->trajectory, frame - start, fps, seed);
      break;
    }
  }
  if (tr.wobble_period_s > 0) {
    // Three different phases so the axes do not move in lockstep.
    const double w = 2.0 * det::kPi * time_s / tr.wobble_period_s;
    const Vec3& a = tr.wobble_amplitude;
    const Mat3 wobble = rotation_from_rpy(a.x * det::sin(w), a.y * det::sin(w + 2.1),
                                          a.z * det::sin(w + 4.2));
    pose.rotation = pose.rotation * wobble;
  }
  pose.translation = pose.translation + tr.offset;
  return pose;
}

int Scene::find_camera(const std::string& camera_name) const {
  for (size_t i = 0; i < cameras.size(); ++i)
    if (cameras[i].name == camera_name) return static_cast<int>(i);
  return -1;
}

int Scene::find_object(const std::string& object_name) const {
  for (size_t i = 0; i < objects.size(); ++i)
    if (objects[i].name == object_name) return static_cast<int>(i);
  return -1;
}

}  // namespace visionpipe::sim
