// visionpipe SDK: the packet types the mission needs.
//
// Conventions: lengths in metres unless a field name says otherwise; angles in radians; pixel
// coordinates with the origin at the centre of the top-left pixel; every 3-D quantity names the
// coordinate frame it is expressed in ("camera0", "body", "world", ...), so that the frame tree
// (frames.hpp) can chain transforms and check them.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "visionpipe/packet.hpp"

namespace visionpipe {

// One image of one camera. Frame index and timestamp travel in the Packet envelope.
struct Image {
  cv::Mat mat;          // any depth/channels; colour images are BGR as OpenCV reads them
  std::string camera;   // camera name, e.g. "left", "cam3"; empty when unknown
  std::string source = {};  // the file it was read from, for messages ("view left03.png"); empty otherwise
};

// A dense disparity map in float pixels, for the left view: x_right = x_left - d.
struct Disparity {
  static constexpr float kInvalid = -std::numeric_limits<float>::infinity();
  cv::Mat values;           // CV_32FC1; invalid pixels hold kInvalid
  int min_disparity = 0;    // smallest disparity the matcher searched
  int num_disparities = 0;  // size of the searched range
  std::string camera;       // camera the map is registered to (the left one)
  static bool is_valid(float d) noexcept { return std::isfinite(d); }
};

struct Detection {
  cv::Rect2d box;        // pixels
  double score = 0.0;    // detector-specific; larger is more confident
  int label = 0;         // class index
  std::string label_name;
};

struct Detections {
  std::vector<Detection> items;
  std::string camera;
  cv::Size image_size;
};

// 3-D points (or the positions of targets) expressed in a named coordinate frame.
struct Points3D {
  std::vector<cv::Point3d> points;   // metres
  std::vector<int> ids;              // optional per-point id (target index); empty or same size
  std::string frame;                 // coordinate frame of the points
};

// Rigid transform p_to = R * p_from + t, i.e. the pose of frame `from` expressed in frame `to`.
struct RigidTransform {
  cv::Matx33d rotation = cv::Matx33d::eye();
  cv::Vec3d translation{0, 0, 0};  // metres
  std::string from_frame;
  std::string to_frame;

  cv::Point3d apply(const cv::Point3d& p) const {
    const cv::Vec3d q = rotation * cv::Vec3d(p.x, p.y, p.z) + translation;
    return {q[0], q[1], q[2]};
  }
  RigidTransform inverse() const {
    RigidTransform inv;
    inv.rotation = rotation.t();
    inv.translation = -(inv.rotation * translation);
    inv.from_frame = to_frame;
    inv.to_frame = from_frame;
    return inv;
  }
  // (*this) ∘ other: first other, then this. other.to_frame must be this->from_frame.
  RigidTransform compose(const RigidTransform& other) const {
    if (!other.to_frame.empty() && !from_frame.empty() && other.to_frame != from_frame)
      VP_THROW("cannot compose transforms: '" << other.from_frame << "'->'" << other.to_frame
                                              << "' then '" << from_frame << "'->'" << to_frame << "'");
    RigidTransform out;
    out.rotation = rotation * other.rotation;
    out.translation = rotation * other.translation + translation;
    out.from_frame = other.from_frame;
    out.to_frame = to_frame;
    return out;
  }
};

// One inertial sample. Orientation as roll/pitch/yaw (Z-Y-X intrinsic), radians.
struct ImuSample {
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  cv::Vec3d angular_velocity{0, 0, 0};     // rad/s, sensor frame
  cv::Vec3d linear_acceleration{0, 0, 0};  // m/s^2, sensor frame
  std::string frame;                       // sensor frame name
};

namespace detail {
// Rotation matrix <-> rotation vector (axis * angle), for blending rotations without calib3d.
inline cv::Vec3d rotation_log(const cv::Matx33d& r) {
  const double c = std::clamp((r(0, 0) + r(1, 1) + r(2, 2) - 1.0) / 2.0, -1.0, 1.0);
  const double angle = std::acos(c);
  const cv::Vec3d axis_sin(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));  // 2 sin(a) axis
  if (angle < 1e-9) return axis_sin * 0.5;
  if (std::abs(M_PI - angle) < 1e-6) {  // near 180 degrees: the axis from the diagonal
    const cv::Vec3d d(std::sqrt(std::max(0.0, (r(0, 0) + 1) / 2)), std::sqrt(std::max(0.0, (r(1, 1) + 1) / 2)),
                      std::sqrt(std::max(0.0, (r(2, 2) + 1) / 2)));
    cv::Vec3d axis = d;
    if (r(0, 1) < 0) axis[1] = -axis[1];
    if (r(0, 2) < 0) axis[2] = -axis[2];
    return axis * angle;
  }
  return axis_sin * (angle / (2.0 * std::sin(angle)));
}
inline cv::Matx33d rotation_exp(const cv::Vec3d& w) {
  const double angle = cv::norm(w);
  if (angle < 1e-12) return cv::Matx33d::eye();
  const cv::Vec3d k = w / angle;
  const cv::Matx33d kx(0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0);
  return cv::Matx33d::eye() + std::sin(angle) * kx + (1 - std::cos(angle)) * (kx * kx);
}
// Angles blended the short way round.
inline double blend_angle(double a, double b, double w) {
  return a + w * std::remainder(b - a, 2.0 * M_PI);
}
}  // namespace detail

// `interpolate` inputs: rates and accelerations linearly, angles the short way round.
template <>
struct Interpolation<ImuSample> {
  static ImuSample blend(const ImuSample& a, const ImuSample& b, double w) {
    ImuSample out = a;
    out.roll = detail::blend_angle(a.roll, b.roll, w);
    out.pitch = detail::blend_angle(a.pitch, b.pitch, w);
    out.yaw = detail::blend_angle(a.yaw, b.yaw, w);
    out.angular_velocity = a.angular_velocity + w * (b.angular_velocity - a.angular_velocity);
    out.linear_acceleration = a.linear_acceleration + w * (b.linear_acceleration - a.linear_acceleration);
    return out;
  }
};

// `interpolate` inputs: translation linearly, rotation along the geodesic (slerp).
template <>
struct Interpolation<RigidTransform> {
  static RigidTransform blend(const RigidTransform& a, const RigidTransform& b, double w) {
    RigidTransform out = a;
    out.translation = a.translation + w * (b.translation - a.translation);
    out.rotation = a.rotation * detail::rotation_exp(w * detail::rotation_log(a.rotation.t() * b.rotation));
    return out;
  }
};

// Named scalar measurements of one frame. Names carry their unit: "mean_error_mm", "bad_1px_pct".
struct Metrics {
  std::map<std::string, double> values;
};

}  // namespace visionpipe

VISIONPIPE_PACKET_TYPE(visionpipe::Image, "image", "one camera image (cv::Mat) with the camera name");
VISIONPIPE_PACKET_TYPE(visionpipe::Disparity, "disparity",
                       "float disparity map of the left view, invalid pixels marked");
VISIONPIPE_PACKET_TYPE(visionpipe::Detections, "detections", "boxes with scores and labels");
VISIONPIPE_PACKET_TYPE(visionpipe::Points3D, "points3d",
                       "3-D points or target positions in a named coordinate frame");
VISIONPIPE_PACKET_TYPE(visionpipe::RigidTransform, "transform",
                       "rigid transform / pose between two named frames");
VISIONPIPE_PACKET_TYPE(visionpipe::ImuSample, "imu", "IMU sample: roll, pitch, yaw, rates");
VISIONPIPE_PACKET_TYPE(visionpipe::Metrics, "metrics", "named scalar measurements with units");
