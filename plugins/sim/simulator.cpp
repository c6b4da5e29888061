#include "simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/core/utility.hpp>


namespace visionpipe::sim {
namespace {

constexpr double kGravity = 9.80665;  // m/s^2
constexpr double kImuStepS = 1e-3;    // finite-difference step for rates and acceleration

// Independent random streams per entity, so adding an object does not move the others.
std::uint64_t object_seed(std::uint64_t seed, size_t index) { return det::hash(seed, 0x0b1ec7ULL, index); }
std::uint64_t camera_seed(std::uint64_t seed, size_t index) { return det::hash(seed, 0xca3e7aULL, index); }
std::uint64_t rig_seed(std::uint64_t seed) { return det::hash(seed, 0x7169ULL); }

RigidTransform to_transform(const Pose& p, std::string from, std::string to) {
  RigidTransform t;
  t.rotation = to_cv(p.rotation);
  t.translation = {p.translation.x, p.translation.y, p.translation.z};
  t.from_frame = std::move(from);
  t.to_frame = std::move(to);
  return t;
}

// Rotation vector (axis * angle) of a rotation; small angles only matter here.
Vec3 rotation_log(const Mat3& r) {
  const double* m = r.m;
  const Vec3 skew{m[7] - m[5], m[2] - m[6], m[3] - m[1]};  // 2 sin(angle) * axis
  const double angle = std::acos(std::clamp((m[0] + m[4] + m[8] - 1.0) * 0.5, -1.0, 1.0));
  if (angle < 1e-9) return skew * 0.5;
  return skew * (angle / (2.0 * std::sin(angle)));
}

const char* shape_name(Object::Shape s) {
  switch (s) {
    case Object::Shape::kSphere: return "sphere";
    case Object::Shape::kBox: return "box";
    case Object::Shape::kCylinder: return "cylinder";
    case Object::Shape::kPlane: return "plane";
  }
  return "?";
}

std::string mount_name(const Scene& scene, const Mount& m) {
  switch (m.kind) {
    case Mount::Kind::kWorld: return "world";
    case Mount::Kind::kBody: return scene.frame_prefix + "body";
    case Mount::Kind::kObject: return scene.objects[m.object].name;
  }
  return "?";
}

}  // namespace

Simulator::Simulator(Scene scene, RenderSettings settings, std::int64_t seed_override)
    : scene_(std::move(scene)),
      seed_(seed_override >= 0 ? static_cast<std::uint64_t>(seed_override) : scene_.seed),
      renderer_(scene_, settings) {
  auto rig = std::make_shared<RigCalibration>();
  rig->scene_name = scene_.name;
  rig->scene_file = scene_.file.string();
  rig->fps = scene_.fps;
  for (size_t i = 0; i < scene_.cameras.size(); ++i) {
    const CameraDesc& c = scene_.cameras[i];
    const CameraModel& m = c.model;
    rig->cameras.push_back({c.name, static_cast<int>(i), m.width, m.height, m.fx, m.fy, m.cx, m.cy,
                            m.lens == Lens::kFisheye,
                            {m.distortion.k1, m.distortion.k2, m.distortion.p1, m.distortion.p2, m.distortion.k3},
                            {m.fisheye.k1, m.fisheye.k2, m.fisheye.k3, m.fisheye.k4},
                            mount_name(scene_, c.mount), c.mono});
  }
  for (size_t i = 0; i < scene_.pairs.size(); ++i) {
    const StereoPair& p = scene_.pairs[i];
    rig->pairs.push_back({static_cast<int>(i), scene_.cameras[p.left].name, scene_.cameras[p.right].name,
                          p.baseline, scene_.cameras[p.left].model.fx});
  }
  calibration_ = std::move(rig);
}

FramePoses Simulator::poses(int frame) const {
  return poses_at(frame);
}

FramePoses Simulator::poses_at(double frame) const {
  FramePoses out;
  if (scene_.body_object >= 0) {  // world-mounted (checked at open): its local pose is its world pose
    const auto index = static_cast<size_t>(scene_.body_object);
    out.body_to_world = evaluate(scene_.objects[index].trajectory, frame, scene_.fps, object_seed(seed_, index));
  } else {
    out.body_to_world = evaluate(scene_.rig_trajectory, frame, scene_.fps, rig_seed(seed_));
  }
  const auto parent = [&](const Mount& m) -> Pose {
    switch (m.kind) {
      case Mount::Kind::kWorld: return {};
      case Mount::Kind::kBody: return out.body_to_world;
      case Mount::Kind::kObject: return out.object_to_world[m.object];  // declared earlier
    }
    return {};
  };
  for (size_t i = 0; i < scene_.objects.size(); ++i) {
    const Object& o = scene_.objects[i];
    const Pose local = evaluate(o.trajectory, frame, scene_.fps, object_seed(seed_, i));
    out.object_to_world.push_back(parent(o.mount).compose(local));
  }
  for (size_t i = 0; i < scene_.cameras.size(); ++i) {
    const CameraDesc& c = scene_.cameras[i];
    Pose view = parent(c.mount).compose(evaluate(c.trajectory, frame, scene_.fps, camera_seed(seed_, i)));
    view.rotation = view.rotation * view_from_optical();
    out.optical_to_world.push_back(view);
  }
  return out;
}

ImuSample Simulator::imu_at(double frame, std::uint64_t sample) const {
  const double h = kImuStepS * scene_.fps;  // the step in frames
  // Central differences; at frame 0 the stencil moves forward, as there is no motion before it.
  const double centre = frame > 0 ? frame : h;
  const ImuDesc& imu = scene_.imu;
  const auto imu_pose = [&](double f) { return poses_at(f).body_to_world.compose(imu.pose); };
  const Pose before = imu_pose(centre - h);
  const Pose after = imu_pose(centre + h);
  const Pose at_centre = imu_pose(centre);
  const Pose now = imu_pose(frame);
  ImuSample s;
  s.frame = scene_.frame_prefix + (imu.posed ? "imu" : "body");
  const Vec3 rpy = rpy_from_rotation(now.rotation);
  s.roll = rpy.x;
  s.pitch = rpy.y;
  s.yaw = rpy.z;
  // Body rates from the relative rotation across the step, as a rotation vector.
  const Vec3 rotation_vector = rotation_log(before.rotation.transposed() * after.rotation);
  s.angular_velocity = cv::Vec3d(rotation_vector.x, rotation_vector.y, rotation_vector.z) * (1.0 / (2.0 * kImuStepS));
  // Specific force: what an accelerometer reads, R^T (a - g) with g pointing down.
  const Vec3 accel_world = (after.translation - at_centre.translation * 2.0 + before.translation) *
                           (1.0 / (kImuStepS * kImuStepS));
  const Vec3 specific = now.rotation.transposed() * (accel_world + Vec3{0, 0, kGravity});
  s.linear_acceleration = {specific.x, specific.y, specific.z};
  s.angular_velocity += cv::Vec3d(imu.gyro_bias.x, imu.gyro_bias.y, imu.gyro_bias.z);
  s.linear_acceleration += cv::Vec3d(imu.accel_bias.x, imu.accel_bias.y, imu.accel_bias.z);
  const ImuNoise& noise = scene_.imu_noise;
  if (noise.angle > 0 || noise.gyro > 0 || noise.accel > 0) {
    // Each robot's IMU its own noise: the same scene rendered for another body_object draws anew.
    std::uint64_t key = det::hash(seed_, 0x1a0ULL, sample);
    if (scene_.body_object >= 0) key = det::hash(key, static_cast<std::uint64_t>(scene_.body_object));
    const auto g = [&](std::uint64_t channel) { return det::gaussian(det::hash(key, channel)); };
    s.roll += noise.angle * g(0);
    s.pitch += noise.angle * g(1);
    s.yaw += noise.angle * g(2);
    for (int k = 0; k < 3; ++k) {
      s.angular_velocity[k] += noise.gyro * g(3 + k);
      s.linear_acceleration[k] += noise.accel * g(6 + k);
    }
  }
  return s;
}

namespace {

struct WaterAt {
  double depth_m = 0;  // below the surface; 0 above it or without water
  double pressure_pa = 101325.0;
};

WaterAt water_at(const Water& water, double body_z) {
  WaterAt at;
  if (!water.present) return at;
  at.depth_m = std::max(0.0, water.surface_z - body_z);
  at.pressure_pa = water.air_pressure + water.density * kGravity * at.depth_m;
  return at;
}

}  // namespace

double Simulator::pressure_reading_pa(double frame, std::uint64_t sample) const {
  const double truth = water_at(scene_.water, poses_at(frame).body_to_world.translation.z).pressure_pa;
  const double sigma = scene_.water.pressure_noise_pa;
  return sigma > 0 ? truth + sigma * det::gaussian(det::hash(seed_, 0x9e55ULL, sample)) : truth;
}

SimFrame Simulator::render(int frame) const {
  SimFrame out;
  const FramePoses poses = this->poses(frame);
  for (size_t c = 0; c < scene_.cameras.size(); ++c)
    out.views.push_back(renderer_.render(static_cast<int>(c), poses.object_to_world, poses.optical_to_world[c],
                                         frame, seed_));

  for (const StereoPair& pair : scene_.pairs) {
    if (pair.fisheye) {  // a fisheye pair's images have no row-aligned disparity before rectifying
      out.disparities.emplace_back();
      continue;
    }
    const cv::Mat& depth = out.views[pair.left].depth;
    const double fb = scene_.cameras[pair.left].model.fx * pair.baseline;
    cv::Mat disparity(depth.size(), CV_32FC1);
    cv::parallel_for_(cv::Range(0, depth.rows), [&](const cv::Range& rows) {
      for (int v = rows.start; v < rows.end; ++v) {
        const float* z = depth.ptr<float>(v);
        float* d = disparity.ptr<float>(v);
        for (int u = 0; u < depth.cols; ++u) d[u] = z[u] > 0 ? static_cast<float>(fb / z[u]) : Disparity::kInvalid;
      }
    });
    out.disparities.push_back(disparity);
  }

  FrameTruth& t = out.truth;
  t.frame = static_cast<std::uint64_t>(frame);
  t.time_s = frame / scene_.fps;
  t.rig = calibration_;
  t.body_to_world = to_transform(poses.body_to_world, scene_.frame_prefix + "body", "world");
  for (size_t c = 0; c < scene_.cameras.size(); ++c)
    t.camera_to_world.push_back(to_transform(poses.optical_to_world[c], scene_.cameras[c].name, "world"));
  t.imu = imu_at(frame, static_cast<std::uint64_t>(frame));
  const WaterAt at = water_at(scene_.water, poses.body_to_world.translation.z);
  t.pressure_pa = at.pressure_pa;
  t.underwater = at.depth_m > 0;
  t.water_depth_m = at.depth_m;

  // Visible-pixel boxes from the centre-sample surface keys.
  const size_t n_objects = scene_.objects.size();
  struct Extent {
    int min_u = std::numeric_limits<int>::max(), min_v = std::numeric_limits<int>::max();
    int max_u = -1, max_v = -1, count = 0;
  };
  std::vector<std::vector<Extent>> extents(scene_.cameras.size(), std::vector<Extent>(n_objects));
  for (size_t c = 0; c < scene_.cameras.size(); ++c) {
    const cv::Mat& keys = out.views[c].keys;
    for (int v = 0; v < keys.rows; ++v) {
      const std::int32_t* k = keys.ptr<std::int32_t>(v);
      for (int u = 0; u < keys.cols; ++u) {
        const int object = object_of_key(k[u]);
        if (object < 0) continue;
        Extent& e = extents[c][object];
        e.min_u = std::min(e.min_u, u);
        e.max_u = std::max(e.max_u, u);
        e.min_v = std::min(e.min_v, v);
        e.max_v = std::max(e.max_v, v);
        ++e.count;
      }
    }
  }

  const Pose world_to_body = poses.body_to_world.inverse();
  for (size_t i = 0; i < n_objects; ++i) {
    const Object& o = scene_.objects[i];
    if (!o.target) continue;
    ObjectTruth ot;
    ot.id = static_cast<int>(i);
    ot.name = o.name;
    ot.shape = shape_name(o.shape);
    ot.radius = o.radius;
    const Pose& pose = poses.object_to_world[i];
    ot.pose = to_transform(pose, o.name, "world");
    ot.position_world = to_cv(pose.translation);
    ot.position_body = to_cv(world_to_body.apply(pose.translation));
    for (size_t c = 0; c < scene_.cameras.size(); ++c) {
      const Vec3 p = poses.optical_to_world[c].inverse().apply(pose.translation);
      ot.position_camera.push_back(to_cv(p));
      double u = 0, v = 0;
      if (scene_.cameras[c].model.project(p.x, p.y, p.z, u, v)) ot.center_px.emplace_back(cv::Point2d(u, v));
      else ot.center_px.emplace_back(std::nullopt);
      const Extent& e = extents[c][i];
      ot.visible_pixels.push_back(e.count);
      if (e.count > 0)  // pixel k covers [k - 0.5, k + 0.5]
        ot.box.emplace_back(cv::Rect2d(e.min_u - 0.5, e.min_v - 0.5, e.max_u - e.min_u + 1.0, e.max_v - e.min_v + 1.0));
      else
        ot.box.emplace_back(std::nullopt);
    }
    t.objects.push_back(std::move(ot));
  }
  return out;
}

}  // namespace visionpipe::sim
