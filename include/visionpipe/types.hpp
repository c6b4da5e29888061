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

#include "visionpipe/codec.hpp"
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
  // Optional: each point's covariance (m^2, in `frame`), empty or same size as points. A stereo
  // triangulator's grows with Z^2 (a disparity error of s px is a depth error of Z^2 s / (f B)).
  std::vector<cv::Matx33d> covariance = {};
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

// One reading of a sensor or a signal (a pressure, a depth): what a runtime profile's selector
// compares with its threshold.
struct Scalar {
  double value = 0.0;
  std::string unit;  // "bar", "m", ...; empty when unitless
};

// `interpolate` inputs: linearly.
template <>
struct Interpolation<Scalar> {
  static Scalar blend(const Scalar& a, const Scalar& b, double w) { return {a.value + w * (b.value - a.value), a.unit}; }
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
VISIONPIPE_PACKET_TYPE(visionpipe::Scalar, "scalar", "one reading (a value and its unit), e.g. a pressure");
VISIONPIPE_PACKET_TYPE(visionpipe::Metrics, "metrics", "named scalar measurements with units");

// Codecs (codec.hpp): the byte layout of each type, for transports between processes.

template <>
struct visionpipe::Codec<visionpipe::Image> {
  static constexpr std::uint32_t kLayoutVersion = 1;
  static void encode(const Image& v, ByteWriter& out) {
    out.mat(v.mat);
    out.text(v.camera);
    out.text(v.source);
  }
  static Image decode(ByteReader& in) {
    Image v;
    v.mat = in.mat("mat");
    v.camera = in.text("camera");
    v.source = in.text("source");
    return v;
  }
};

template <>
struct visionpipe::Codec<visionpipe::Disparity> {
  static constexpr std::uint32_t kLayoutVersion = 1;
  static void encode(const Disparity& v, ByteWriter& out) {
    out.mat(v.values);
    out.number<std::int32_t>(v.min_disparity);
    out.number<std::int32_t>(v.num_disparities);
    out.text(v.camera);
  }
  static Disparity decode(ByteReader& in) {
    Disparity v;
    v.values = in.mat("values");
    if (!v.values.empty() && v.values.type() != CV_32FC1) in.fail("values", "is not CV_32FC1");
    v.min_disparity = in.number<std::int32_t>("min_disparity");
    v.num_disparities = in.number<std::int32_t>("num_disparities");
    v.camera = in.text("camera");
    return v;
  }
};

template <>
struct visionpipe::Codec<visionpipe::Detections> {
  static constexpr std::uint32_t kLayoutVersion = 1;
  static void encode(const Detections& v, ByteWriter& out) {
    out.count(v.items.size());
    for (const Detection& d : v.items) {
      for (double x : {d.box.x, d.box.y, d.box.width, d.box.height}) out.number(x);
      out.number(d.score);
      out.number<std::int32_t>(d.label);
      out.text(d.label_name);
    }
    out.text(v.camera);
    out.size(v.image_size);
  }
  static Detections decode(ByteReader& in) {
    Detections v;
    const size_t n = in.count("items", 5 * sizeof(double) + sizeof(std::int32_t) + sizeof(std::uint64_t));
    v.items.resize(n);
    for (Detection& d : v.items) {
      d.box.x = in.number<double>("items.box");
      d.box.y = in.number<double>("items.box");
      d.box.width = in.number<double>("items.box");
      d.box.height = in.number<double>("items.box");
      d.score = in.number<double>("items.score");
      d.label = in.number<std::int32_t>("items.label");
      d.label_name = in.text("items.label_name");
    }
    v.camera = in.text("camera");
    v.image_size = in.size("image_size");
    return v;
  }
};

template <>
struct visionpipe::Codec<visionpipe::Points3D> {
  static constexpr std::uint32_t kLayoutVersion = 1;
  static void encode(const Points3D& v, ByteWriter& out) {
    out.count(v.points.size());
    for (const cv::Point3d& p : v.points) out.point(p);
    out.count(v.ids.size());
    for (int id : v.ids) out.number<std::int32_t>(id);
    out.count(v.covariance.size());
    for (const cv::Matx33d& c : v.covariance) out.matrix(c);
    out.text(v.frame);
  }
  static Points3D decode(ByteReader& in) {
    Points3D v;
    v.points.resize(in.count("points", 3 * sizeof(double)));
    for (cv::Point3d& p : v.points) p = in.point("points");
    v.ids.resize(in.count("ids", sizeof(std::int32_t)));
    for (int& id : v.ids) id = in.number<std::int32_t>("ids");
    if (!v.ids.empty() && v.ids.size() != v.points.size()) in.fail("ids", "has another count than 'points'");
    v.covariance.resize(in.count("covariance", 9 * sizeof(double)));
    for (cv::Matx33d& c : v.covariance) c = in.matrix<3, 3>("covariance");
    if (!v.covariance.empty() && v.covariance.size() != v.points.size())
      in.fail("covariance", "has another count than 'points'");
    v.frame = in.text("frame");
    return v;
  }
};

template <>
struct visionpipe::Codec<visionpipe::RigidTransform> {
  static constexpr std::uint32_t kLayoutVersion = 1;
  static void encode(const RigidTransform& v, ByteWriter& out) {
    out.matrix(v.rotation);
    out.matrix(cv::Matx31d(v.translation));
    out.text(v.from_frame);
    out.text(v.to_frame);
  }
  static RigidTransform decode(ByteReader& in) {
    RigidTransform v;
    v.rotation = in.matrix<3, 3>("rotation");
    const cv::Matx31d t = in.matrix<3, 1>("translation");
    v.translation = {t(0), t(1), t(2)};
    v.from_frame = in.text("from_frame");
    v.to_frame = in.text("to_frame");
    return v;
  }
};

template <>
struct visionpipe::Codec<visionpipe::ImuSample> {
  static constexpr std::uint32_t kLayoutVersion = 1;
  static void encode(const ImuSample& v, ByteWriter& out) {
    for (double x : {v.roll, v.pitch, v.yaw}) out.number(x);
    out.matrix(cv::Matx31d(v.angular_velocity));
    out.matrix(cv::Matx31d(v.linear_acceleration));
    out.text(v.frame);
  }
  static ImuSample decode(ByteReader& in) {
    ImuSample v;
    v.roll = in.number<double>("roll");
    v.pitch = in.number<double>("pitch");
    v.yaw = in.number<double>("yaw");
    const cv::Matx31d w = in.matrix<3, 1>("angular_velocity"), a = in.matrix<3, 1>("linear_acceleration");
    v.angular_velocity = {w(0), w(1), w(2)};
    v.linear_acceleration = {a(0), a(1), a(2)};
    v.frame = in.text("frame");
    return v;
  }
};

template <>
struct visionpipe::Codec<visionpipe::Scalar> {
  static constexpr std::uint32_t kLayoutVersion = 1;
  static void encode(const Scalar& v, ByteWriter& out) {
    out.number(v.value);
    out.text(v.unit);
  }
  static Scalar decode(ByteReader& in) {
    Scalar v;
    v.value = in.number<double>("value");
    v.unit = in.text("unit");
    return v;
  }
};

template <>
struct visionpipe::Codec<visionpipe::Metrics> {
  static constexpr std::uint32_t kLayoutVersion = 1;
  static void encode(const Metrics& v, ByteWriter& out) {
    out.count(v.values.size());
    for (const auto& [name, value] : v.values) {
      out.text(name);
      out.number(value);
    }
  }
  static Metrics decode(ByteReader& in) {
    Metrics v;
    const size_t n = in.count("values", sizeof(std::uint64_t) + sizeof(double));
    for (size_t i = 0; i < n; ++i) {
      std::string name = in.text("values.name");
      const double value = in.number<double>("values.value");
      // In the order encode writes them (the map's), so one set of values has one spelling.
      if (!v.values.empty() && !(v.values.rbegin()->first < name))
        in.fail("values", "names '" + name + "' out of order or twice");
      v.values.emplace_hint(v.values.end(), std::move(name), value);
    }
    return v;
  }
};
