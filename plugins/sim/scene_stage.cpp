#include "scene_stage.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "detmath.hpp"


namespace visionpipe::sim {

void SceneStage::Params::declare(ParamBinder<Params>& b) {
  b.field("scene", &Params::scene, "scene file (YAML); format in the sim.scene header").path().required();
  b.field("frames", &Params::frames, "number of frames; 0 = the scene's `frames` (from first_frame on)").min(0);
  b.field("first_frame", &Params::first_frame, "the scene's frame the run starts at (its time, first_frame / fps)").min(0);
  b.field("seed", &Params::seed, "replaces the scene's seed (noise, random trajectories); -1 = keep").min(-1);
  b.field("antialias", &Params::antialias, "supersample edge pixels, every pixel, or none")
      .choices({"edges", "all", "off"});
  b.field("samples", &Params::samples, "supersampling grid per axis").range(2, 8);
  b.field("offset_object", &Params::offset_object, "object of the scene moved by offset_m; empty = none");
  b.field("offset_m", &Params::offset_m, "added to offset_object's position, in its mount's frame (x, y, z)")
      .unit("m").range(-1000, 1000).check(checks::list_size(3));
  declare_start_jitter(b);
  b.field("wobble_object", &Params::wobble_object, "object of the scene that rocks by wobble_deg; empty = none");
  b.field("wobble_deg", &Params::wobble_deg, "wobble_object's roll, pitch and yaw amplitudes (sinusoidal)")
      .unit("deg").range(0, 90).check(checks::list_size(3));
  b.field("wobble_period_s", &Params::wobble_period_s, "period of wobble_object's rocking").unit("s").range(0.01, 1e6);
  b.field("body_object", &Params::body_object,
          "object of the scene the rig rides on (a robot observing the others); empty = the rig's own pose");
  b.field("frame_prefix", &Params::frame_prefix,
          "put before the cameras', body's and IMU's frame names (a robot's namespace, e.g. r2/)");
}

Contract SceneStage::contract() {
  Contract c;
  c.output(kImage).output(kDepth).output(kDisparity).output(kBoxes).output(kPositions);
  c.timed_source();
  c.output(kPositionsWorld).output(kPositionsBody).output(kRigPose).output(kTargetPoseBody).output(kImu).output(kEnvironment)
      .output(kPressure).output(kTruth);
  c.metric("frames_count", "count", MetricGoal::kNone, "frames rendered")
      .metric("cameras_count", "count", MetricGoal::kNone, "cameras of the scene")
      .metric("imu_samples_count", "count", MetricGoal::kNone, "IMU samples at the scene's imu.rate_hz (0 without)")
      .metric("pressure_samples_count", "count", MetricGoal::kNone,
              "pressure readings at the scene's water.pressure.rate_hz (0 without)")
      .metric("antialiased_pixels_pct", "pct", MetricGoal::kNone, "mean share of pixels that needed antialiasing");
  return c;
}

namespace {

// The index of the object a parameter (offset_object, wobble_object, body_object) names; an
// unknown name is an error listing the scene's objects.
size_t object_named(const Scene& scene, const std::string& name, const char* param, const std::string& scene_file) {
  const int index = scene.find_object(name);
  if (index < 0) {
    std::string names;
    for (const Object& o : scene.objects) names += (names.empty() ? "" : ", ") + o.name;
    VP_THROW(param << " '" << name << "': scene '" << scene_file << "' has no such object (objects: " << names << ")");
  }
  return static_cast<size_t>(index);
}

bool is_identity(const Pose& pose) {
  const Mat3 identity;
  for (int k = 0; k < 9; ++k)
    if (pose.rotation.m[k] != identity.m[k]) return false;
  return pose.translation.x == 0 && pose.translation.y == 0 && pose.translation.z == 0;
}

}  // namespace

void SceneStage::ride_on_object(Scene& scene) const {
  const size_t index = object_named(scene, params_.body_object, "body_object", params_.scene);
  Object& object = scene.objects[index];
  if (object.mount.kind != Mount::Kind::kWorld)
    VP_THROW("body_object '" << params_.body_object << "' of scene '" << params_.scene
                             << "' is mounted on another frame than the world: the rig can only ride on a world-mounted object");
  if (scene.rig_trajectory.kind != Trajectory::Kind::kStatic || !is_identity(scene.rig_trajectory.pose))
    VP_THROW("body_object '" << params_.body_object << "': the rig of scene '" << params_.scene
                             << "' has a pose or trajectory of its own, which the object's would replace: remove it");
  for (const Object& o : scene.objects)
    if (o.mount.kind == Mount::Kind::kBody)
      VP_THROW("body_object '" << params_.body_object << "': object '" << o.name << "' of scene '" << params_.scene
                               << "' is mounted on the body; mount it on '" << params_.body_object << "' instead");
  scene.body_object = static_cast<int>(index);
  object.target = false;
}

void SceneStage::open(const OpenContext& ctx) {
  RenderSettings settings;
  settings.samples = params_.samples;
  settings.antialias = params_.antialias == "all"   ? RenderSettings::Antialias::kAll
                       : params_.antialias == "off" ? RenderSettings::Antialias::kOff
                                                    : RenderSettings::Antialias::kEdges;
  Scene scene = load_scene(params_.scene);
  if (!params_.offset_object.empty()) {
    Trajectory& t = scene.objects[object_named(scene, params_.offset_object, "offset_object", params_.scene)].trajectory;
    t.offset = t.offset + Vec3{params_.offset_m[0], params_.offset_m[1], params_.offset_m[2]};
  }
  if (!params_.wobble_object.empty()) {
    Trajectory& t = scene.objects[object_named(scene, params_.wobble_object, "wobble_object", params_.scene)].trajectory;
    t.wobble_amplitude = Vec3{params_.wobble_deg[0], params_.wobble_deg[1], params_.wobble_deg[2]} * (det::kPi / 180.0);
    t.wobble_period_s = params_.wobble_period_s;
  }
  if (!params_.body_object.empty()) ride_on_object(scene);
  if (!params_.frame_prefix.empty())
    for (CameraDesc& camera : scene.cameras) camera.name = params_.frame_prefix + camera.name;
  scene.frame_prefix = params_.frame_prefix;
  jitter_rig_start(scene, params_.start_jitter_m, params_.start_yaw_jitter_deg, params_.seed, params_.scene);
  if (params_.first_frame > 0 && params_.first_frame >= scene.frames)
    VP_THROW("first_frame " << params_.first_frame << ": scene '" << params_.scene << "' has " << scene.frames
                            << " frame(s), 0 to " << scene.frames - 1);
  next_frame_ = params_.first_frame;
  frames_ = params_.first_frame + (params_.frames > 0 ? params_.frames : scene.frames - params_.first_frame);
  // The IMU and the pressure sensor start with the first frame: their first samples are the first
  // at or after that time.
  const auto starting = [&](double rate_hz) {
    return RateStream{rate_hz, rate_hz > 0 ? static_cast<std::uint64_t>(std::ceil(params_.first_frame / scene.fps * rate_hz - 1e-9))
                                           : 0};
  };
  imu_stream_ = starting(scene.imu.rate_hz);
  pressure_stream_ = starting(scene.water.present ? scene.water.pressure_rate_hz : 0.0);
  simulator_ = std::make_unique<Simulator>(std::move(scene), settings, params_.seed);
  const Scene& s = simulator_->scene();
  for (std::string_view port : {kImage.name, kDepth.name, kBoxes.name, kPositions.name})
    ctx.set_output_size(port, s.cameras.size());
  ctx.set_output_size(kDisparity.name, s.pairs.size());
  ctx.set_output_size(kTargetPoseBody.name, s.objects.size());
  std::ostringstream os;
  os << "scene '" << (s.name.empty() ? params_.scene : s.name) << "': " << s.cameras.size() << " camera(s), "
     << s.pairs.size() << " stereo pair(s), " << s.objects.size() << " object(s), " << frames_ - params_.first_frame << " frame(s)"
     << (params_.first_frame > 0 ? " from frame " + std::to_string(params_.first_frame) : std::string());
  ctx.log(LogLevel::kInfo, os.str());
}

std::int64_t SceneStage::frame_timestamp_ns(int frame) const {
  return static_cast<std::int64_t>(std::llround(frame / simulator_->scene().fps * 1e9));
}

std::int64_t SceneStage::RateStream::timestamp_ns(std::uint64_t sample) const {
  return static_cast<std::int64_t>(std::llround(static_cast<double>(sample) / rate_hz * 1e9));
}

bool SceneStage::RateStream::pending(std::int64_t last_frame_ns) const {
  return rate_hz > 0 && timestamp_ns(next) <= last_frame_ns;
}

bool SceneStage::pending(const RateStream& stream) const {
  return frames_ > 0 && stream.pending(frame_timestamp_ns(frames_ - 1));
}

std::optional<std::int64_t> SceneStage::next_timestamp_ns() {
  std::optional<std::int64_t> next;
  if (next_frame_ < frames_) next = frame_timestamp_ns(next_frame_);
  for (const RateStream* stream : {&imu_stream_, &pressure_stream_}) {
    if (!pending(*stream)) continue;
    const std::int64_t t = stream->timestamp_ns(stream->next);
    if (!next || t < *next) next = t;
  }
  return next;
}

void SceneStage::process(ProcessContext& ctx) {
  const std::optional<std::int64_t> now = next_timestamp_ns();
  if (!now) {
    ctx.end_of_stream();
    return;
  }
  ctx.set_timestamp_ns(*now);
  if (next_frame_ < frames_ && frame_timestamp_ns(next_frame_) == *now) emit_frame(ctx, next_frame_++);
  const Scene& scene = simulator_->scene();
  if (pending(imu_stream_) && imu_stream_.timestamp_ns(imu_stream_.next) == *now) {
    const double frame_position = static_cast<double>(imu_stream_.next) / imu_stream_.rate_hz * scene.fps;
    ctx.put(kImu, simulator_->imu_at(frame_position, imu_stream_.next));
    ++imu_stream_.next;
  }
  if (pending(pressure_stream_) && pressure_stream_.timestamp_ns(pressure_stream_.next) == *now) {
    const double frame_position = static_cast<double>(pressure_stream_.next) / pressure_stream_.rate_hz * scene.fps;
    ctx.put(kPressure, Scalar{simulator_->pressure_reading_pa(frame_position, pressure_stream_.next) / 1e5, "bar"});
    ++pressure_stream_.next;
  }
}

void SceneStage::emit_frame(ProcessContext& ctx, int frame) {
  const Scene& scene = simulator_->scene();
  SimFrame f = simulator_->render(frame);
  const FrameTruth& truth = f.truth;

  size_t pixels = 0, antialiased = 0;
  for (size_t c = 0; c < f.views.size(); ++c) {
    const std::string& camera = scene.cameras[c].name;
    RenderedView& view = f.views[c];
    pixels += view.image.total();
    antialiased += static_cast<size_t>(view.antialiased_pixels);
    ctx.put_at(kImage, c, Image{view.image, camera});
    ctx.put_at(kDepth, c, Image{view.depth, camera});

    Detections boxes;
    boxes.camera = camera;
    boxes.image_size = view.image.size();
    Points3D positions;
    positions.frame = camera;
    for (const ObjectTruth& o : truth.objects) {
      positions.points.push_back(o.position_camera[c]);
      positions.ids.push_back(o.id);
      if (o.box[c]) boxes.items.push_back({*o.box[c], 1.0, o.id, o.name});
    }
    ctx.put_at(kBoxes, c, std::move(boxes));
    ctx.put_at(kPositions, c, std::move(positions));
  }
  for (size_t p = 0; p < f.disparities.size(); ++p) {
    if (f.disparities[p].empty()) continue;  // a fisheye pair: no disparity truth
    Disparity d;
    d.values = f.disparities[p];
    d.camera = scene.cameras[scene.pairs[p].left].name;
    double largest = 0;
    for (int v = 0; v < d.values.rows; ++v) {
      const float* row = d.values.ptr<float>(v);
      for (int u = 0; u < d.values.cols; ++u)
        if (Disparity::is_valid(row[u]) && row[u] > largest) largest = row[u];
    }
    d.min_disparity = 0;
    d.num_disparities = static_cast<int>(std::ceil(largest)) + 1;
    ctx.put_at(kDisparity, p, std::move(d));
  }

  Points3D world, body;
  world.frame = "world";
  body.frame = scene.frame_prefix + "body";
  for (const ObjectTruth& o : truth.objects) {
    world.points.push_back(o.position_world);
    world.ids.push_back(o.id);
    body.points.push_back(o.position_body);
    body.ids.push_back(o.id);
  }
  ctx.put(kPositionsWorld, std::move(world));
  ctx.put(kPositionsBody, std::move(body));
  ctx.put(kRigPose, truth.body_to_world);
  const RigidTransform world_to_body = truth.body_to_world.inverse();
  for (const ObjectTruth& o : truth.objects) {
    ctx.put_at(kTargetPoseBody, static_cast<size_t>(o.id), world_to_body.compose(o.pose));  // o.name -> body
  }
  if (scene.imu.rate_hz == 0) ctx.put(kImu, truth.imu);  // else at its own rate (process)
  Metrics environment;
  environment.values = {{"pressure_pa", truth.pressure_pa},
                        {"water_depth_m", truth.water_depth_m},
                        {"underwater", truth.underwater ? 1.0 : 0.0}};
  ctx.put(kEnvironment, std::move(environment));
  ctx.put(kTruth, std::move(f.truth));
  if (pixels > 0) antialiased_fraction_sum_ += static_cast<double>(antialiased) / static_cast<double>(pixels);
}

Metrics SceneStage::metrics() const {
  Metrics m;
  const double rendered = next_frame_ - params_.first_frame;
  m.values["frames_count"] = rendered;
  m.values["imu_samples_count"] = static_cast<double>(imu_stream_.next);
  m.values["pressure_samples_count"] = static_cast<double>(pressure_stream_.next);
  m.values["cameras_count"] = simulator_ ? static_cast<double>(simulator_->scene().cameras.size()) : 0.0;
  m.values["antialiased_pixels_pct"] = rendered > 0 ? 100.0 * antialiased_fraction_sum_ / rendered : 0.0;
  return m;
}

}  // namespace visionpipe::sim
