// sim: small value types for 3-D geometry (vectors, rotations, rigid poses).
//
// Frames used by the simulator (see scene_stage.hpp): world and body are right-handed with x forward,
// y left, z up; a camera's optical frame is OpenCV's (x right, y down, z along the optical axis).
// Angles in the scene file are degrees, roll-pitch-yaw applied as R = Rz(yaw) * Ry(pitch) * Rx(roll)
// (positive pitch tilts the x axis down, positive yaw turns it left).
#pragma once

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "detmath.hpp"

namespace visionpipe::sim {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3 operator-() const { return {-x, -y, -z}; }
  Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  bool operator==(const Vec3&) const = default;
};

inline double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
inline Vec3 normalized(const Vec3& a) {
  const double n = norm(a);
  return n > 0 ? a * (1.0 / n) : a;
}

// Row-major 3x3 rotation.
struct Mat3 {
  double m[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3 operator*(const Vec3& v) const {
    return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
            m[6] * v.x + m[7] * v.y + m[8] * v.z};
  }
  Mat3 operator*(const Mat3& o) const {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        r.m[3 * i + j] = m[3 * i] * o.m[j] + m[3 * i + 1] * o.m[3 + j] + m[3 * i + 2] * o.m[6 + j];
    return r;
  }
  Mat3 transposed() const {
    return {{m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]}};
  }
  Vec3 column(int j) const { return {m[j], m[3 + j], m[6 + j]}; }
  static Mat3 from_columns(const Vec3& a, const Vec3& b, const Vec3& c) {
    return {{a.x, b.x, c.x, a.y, b.y, c.y, a.z, b.z, c.z}};
  }
};

// R = Rz(yaw) * Ry(pitch) * Rx(roll), radians, with the deterministic sin/cos.
inline Mat3 rotation_from_rpy(double roll, double pitch, double yaw) {
  const double cr = det::cos(roll), sr = det::sin(roll);
  const double cp = det::cos(pitch), sp = det::sin(pitch);
  const double cy = det::cos(yaw), sy = det::sin(yaw);
  return {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
           sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,  //
           -sp, cp * sr, cp * cr}};
}

// Inverse of rotation_from_rpy (pitch in [-pi/2, pi/2]). Ground truth only: uses std functions.
inline Vec3 rpy_from_rotation(const Mat3& r) {
  const double pitch = std::asin(std::clamp(-r.m[6], -1.0, 1.0));
  const double roll = std::atan2(r.m[7], r.m[8]);
  const double yaw = std::atan2(r.m[3], r.m[0]);
  return {roll, pitch, yaw};
}

// Rigid pose: p_parent = rotation * p_local + translation.
struct Pose {
  Mat3 rotation;
  Vec3 translation;
  Vec3 apply(const Vec3& p) const { return rotation * p + translation; }
  Pose compose(const Pose& child) const {  // this ∘ child
    return {rotation * child.rotation, rotation * child.translation + translation};
  }
  Pose inverse() const {
    const Mat3 rt = rotation.transposed();
    return {rt, -(rt * translation)};
  }
};

// The optical frame of a camera that looks along +x of its "view" frame (x fwd, y left, z up):
// optical x = -view y, optical y = -view z, optical z = view x. Columns: optical axes in view frame.
inline Mat3 view_from_optical() {
  return Mat3::from_columns({0, -1, 0}, {0, 0, -1}, {1, 0, 0});
}

inline cv::Point3d to_cv(const Vec3& v) { return {v.x, v.y, v.z}; }
inline cv::Matx33d to_cv(const Mat3& r) {
  return {r.m[0], r.m[1], r.m[2], r.m[3], r.m[4], r.m[5], r.m[6], r.m[7], r.m[8]};
}

}  // namespace visionpipe::sim
