// Scene file parser. Every message starts with "<file>:<line>:<column>: " taken from yaml-cpp marks
// (1-based), names the key or value, and says what was expected. Unknown keys are errors (with the
// nearest valid key), so a typo never silently falls back to a default.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>
#include <string_view>

#include <visionpipe/error.hpp>

#include "scene.hpp"

namespace visionpipe::sim {
namespace {

constexpr double kDeg = det::kPi / 180.0;

size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string join(std::initializer_list<std::string_view> names) {
  std::string out;
  size_t i = 0;
  for (auto n : names) {
    out += (i == 0 ? "" : (i + 1 == names.size() ? " or " : ", "));
    out += n;
    ++i;
  }
  return out;
}

class Reader {
 public:
  explicit Reader(std::filesystem::path file) : file_(std::move(file)) {}

  std::string where(const YAML::Mark& mark) const {
    std::ostringstream os;
    os << file_.string() << ':' << (mark.line + 1) << ':' << (mark.column + 1);
    return os.str();
  }
  std::string where(const YAML::Node& node) const { return where(node.Mark()); }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const {
    VP_THROW(where(node) << ": " << message);
  }

  void expect_map(const YAML::Node& node, std::string_view what) const {
    if (!node.IsMap()) fail(node, std::string(what) + " must be a mapping");
  }

  // Every key of `map` must be one of `allowed`.
  void check_keys(const YAML::Node& map, std::string_view what,
                  std::initializer_list<std::string_view> allowed) const {
    expect_map(map, what);
    for (const auto& entry : map) {
      const std::string key = entry.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string_view best;
      size_t best_distance = 3;  // suggest only close names
      for (auto name : allowed) {
        const size_t d = edit_distance(key, name);
        if (d < best_distance) {
          best_distance = d;
          best = name;
        }
      }
      std::ostringstream os;
      os << "unknown key '" << key << "' in " << what;
      if (!best.empty()) os << " (did you mean '" << best << "'?)";
      else os << " (expected one of: " << join(allowed) << ")";
      fail(entry.first, os.str());
    }
  }

  double number(const YAML::Node& node, std::string_view what) const {
    if (!node.IsScalar()) fail(node, std::string(what) + " must be a number");
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, std::string(what) + " must be a number, got '" + node.Scalar() + "'");
    }
  }

  double number(const YAML::Node& map, const char* key, double fallback, double lo, double hi,
                std::string_view context) const {
    const YAML::Node node = map[key];
    if (!node) return fallback;
    const std::string what = std::string(context) + "." + key;
    const double v = number(node, what);
    if (!(v >= lo && v <= hi)) {
      std::ostringstream os;
      os << what << " must be in [" << lo << ", " << hi << "], got " << v;
      fail(node, os.str());
    }
    return v;
  }

  double positive(const YAML::Node& map, const char* key, double fallback,
                  std::string_view context) const {
    const YAML::Node node = map[key];
    if (!node) return fallback;
    const std::string what = std::string(context) + "." + key;
    const double v = number(node, what);
    if (!(v > 0) || !std::isfinite(v)) {
      std::ostringstream os;
      os << what << " must be positive, got " << v;
      fail(node, os.str());
    }
    return v;
  }

  double required_positive(const YAML::Node& map, const char* key, std::string_view context) const {
    if (!map[key]) fail(map, std::string(context) + " needs '" + key + "'");
    return positive(map, key, 0, context);
  }

  int integer(const YAML::Node& map, const char* key, int fallback, int lo, int hi,
              std::string_view context) const {
    const YAML::Node node = map[key];
    if (!node) return fallback;
    const std::string what = std::string(context) + "." + key;
    int v = 0;
    try {
      if (!node.IsScalar()) throw YAML::Exception(node.Mark(), "");
      v = node.as<int>();
    } catch (const YAML::Exception&) {
      fail(node, what + " must be an integer");
    }
    if (v < lo || v > hi) {
      std::ostringstream os;
      os << what << " must be in [" << lo << ", " << hi << "], got " << v;
      fail(node, os.str());
    }
    return v;
  }

  bool boolean(const YAML::Node& map, const char* key, bool fallback, std::string_view context) const {
    const YAML::Node node = map[key];
    if (!node) return fallback;
    try {
      if (!node.IsScalar()) throw YAML::Exception(node.Mark(), "");
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(node, std::string(context) + "." + key + " must be true or false");
    }
  }

  std::string string(const YAML::Node& map, const char* key, const std::string& fallback,
                     std::string_view context) const {
    const YAML::Node node = map[key];
    if (!node) return fallback;
    if (!node.IsScalar()) fail(node, std::string(context) + "." + key + " must be a string");
    return node.Scalar();
  }

  Vec3 vec3(const YAML::Node& node, std::string_view what) const {
    if (!node.IsSequence() || node.size() != 3) fail(node, std::string(what) + " must be a list [x, y, z]");
    return {number(node[0], what), number(node[1], what), number(node[2], what)};
  }
  Vec3 vec3(const YAML::Node& map, const char* key, Vec3 fallback, std::string_view context) const {
    const YAML::Node node = map[key];
    return node ? vec3(node, std::string(context) + "." + key) : fallback;
  }

  // [r, g, b] in 0..255, or a colour name.
  Rgb color(const YAML::Node& node, std::string_view what) const {
    static const std::map<std::string, std::array<int, 3>> kNamed = {
        {"black", {0, 0, 0}},        {"white", {255, 255, 255}}, {"grey", {128, 128, 128}},
        {"gray", {128, 128, 128}},   {"red", {220, 30, 30}},     {"green", {30, 180, 60}},
        {"blue", {30, 60, 220}},     {"yellow", {240, 220, 30}}, {"orange", {250, 140, 20}},
        {"cyan", {30, 200, 220}},    {"magenta", {210, 40, 200}}};
    if (node.IsScalar()) {
      const auto it = kNamed.find(node.Scalar());
      if (it == kNamed.end())
        fail(node, std::string(what) + ": unknown colour name '" + node.Scalar() +
                       "' (use [r, g, b] in 0..255 or black, white, grey, red, green, blue, "
                       "yellow, orange, cyan, magenta)");
      return {it->second[0] / 255.0f, it->second[1] / 255.0f, it->second[2] / 255.0f};
    }
    if (!node.IsSequence() || node.size() != 3) fail(node, std::string(what) + " must be [r, g, b] in 0..255");
    float c[3];
    for (int i = 0; i < 3; ++i) {
      const double v = number(node[i], what);
      if (!(v >= 0 && v <= 255)) fail(node[i], std::string(what) + " components must be in 0..255");
      c[i] = static_cast<float>(v / 255.0);
    }
    return {c[0], c[1], c[2]};
  }
  Rgb color(const YAML::Node& map, const char* key, Rgb fallback, std::string_view context) const {
    const YAML::Node node = map[key];
    return node ? color(node, std::string(context) + "." + key) : fallback;
  }

  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
};

class SceneParser {
 public:
  SceneParser(const Reader& reader, Scene& scene) : r_(reader), scene_(scene) {}

  void parse(const YAML::Node& root) {
    if (!root || root.IsNull()) VP_THROW(r_.file().string() << ":1:1: the scene file is empty");
    r_.check_keys(root, "the scene",
                  {"name", "description", "fps", "frames", "seed", "background", "light",
                   "photometric", "water", "imu", "rig", "objects"});
    scene_.name = r_.string(root, "name", "", "scene");
    scene_.description = r_.string(root, "description", "", "scene");
    scene_.fps = r_.positive(root, "fps", 10, "scene");
    scene_.frames = r_.integer(root, "frames", 1, 1, 100000000, "scene");
    scene_.seed = static_cast<std::uint64_t>(r_.integer(root, "seed", 1, 0, 2147483647, "scene"));
    scene_.background = r_.color(root, "background", scene_.background, "scene");
    if (const auto n = root["light"]) parse_light(n);
    if (const auto n = root["photometric"]) parse_photometric(n);
    if (const auto n = root["water"]) parse_water(n);
    if (const auto n = root["imu"]) parse_imu(n);
    // Objects before the rig: cameras may be mounted on objects.
    if (const auto n = root["objects"]) parse_objects(n);
    if (!root["rig"]) r_.fail(root, "the scene needs a 'rig' with at least one camera");
    if (root["rig"].IsMap() && root["rig"]["file"]) parse_rig_file(root["rig"]);
    else parse_rig(root["rig"]);
  }

  // `rig: {file: rig.yaml, pose: ...}`: the cameras (intrinsics, poses in the body) and
  // stereo_pairs come from a rig file, relative to the scene file, in the layout of a scene's rig
  // block, so scenes and pipelines share one rig; where the body is in the world (pose or
  // trajectory) stays the scene's. Errors name the rig file's lines.
  void parse_rig_file(const YAML::Node& n) {
    r_.check_keys(n, "rig", {"file", "pose", "trajectory"});
    scene_.rig_trajectory = parse_placement(n, "rig", scene_.frames);
    std::filesystem::path path = r_.string(n, "file", "", "rig");
    if (path.is_relative()) path = r_.file().parent_path() / path;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
      r_.fail(n["file"], "rig file '" + path.string() + "' does not exist or is not a file");
    constexpr std::uintmax_t kMaxRigBytes = 1u << 20;
    if (std::filesystem::file_size(path, ec) > kMaxRigBytes)
      r_.fail(n["file"], "rig file '" + path.string() + "' is larger than 1 MB; a rig file is a few cameras");
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    const Reader rig_reader(path);
    YAML::Node rig_root;
    try {
      rig_root = YAML::Load(text.str());
    } catch (const YAML::ParserException& e) {
      VP_THROW(rig_reader.where(e.mark) << ": YAML syntax error: " << e.msg);
    }
    if (!rig_root.IsMap()) VP_THROW(path.string() << ":1:1: a rig file is a mapping with 'rig:'");
    rig_reader.check_keys(rig_root, "the rig file", {"name", "description", "rig"});
    const YAML::Node rig = rig_root["rig"];
    if (!rig || !rig.IsMap()) rig_reader.fail(rig ? rig : rig_root, "a rig file needs 'rig:', a mapping (cameras, stereo_pairs)");
    rig_reader.check_keys(rig, "rig (in a rig file; the body's pose in the world is the scene's)", {"cameras", "stereo_pairs"});
    SceneParser(rig_reader, scene_).parse_cameras_and_pairs(rig);
    scene_.rig_file = path;
  }

 private:
  void parse_light(const YAML::Node& n) {
    r_.check_keys(n, "light", {"direction", "ambient", "diffuse"});
    Light& l = scene_.light;
    l.direction = r_.vec3(n, "direction", l.direction, "light");
    if (norm(l.direction) == 0) r_.fail(n["direction"], "light.direction must not be zero");
    l.direction = normalized(l.direction);
    l.ambient = static_cast<float>(r_.number(n, "ambient", l.ambient, 0, 10, "light"));
    l.diffuse = static_cast<float>(r_.number(n, "diffuse", l.diffuse, 0, 10, "light"));
  }

  void parse_photometric(const YAML::Node& n) {
    r_.check_keys(n, "photometric", {"noise_sigma", "blur_sigma", "underwater", "through_glass"});
    Photometric& p = scene_.photometric;
    p.noise_sigma = r_.number(n, "noise_sigma", 0, 0, 255, "photometric");
    p.blur_sigma = r_.number(n, "blur_sigma", 0, 0, 50, "photometric");
    if (const auto u = n["underwater"]) {
      if (u.IsScalar()) {
        p.underwater = r_.boolean(n, "underwater", false, "photometric");
      } else {
        r_.check_keys(u, "photometric.underwater", {"attenuation", "water_color"});
        p.underwater = true;
        if (const auto a = u["attenuation"]) {
          const Vec3 v = r_.vec3(a, "photometric.underwater.attenuation");
          if (v.x < 0 || v.y < 0 || v.z < 0) r_.fail(a, "attenuation coefficients (1/m) must be >= 0");
          p.attenuation = {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
        }
        p.water_color = r_.color(u, "water_color", p.water_color, "photometric.underwater");
      }
    }
    if (const auto g = n["through_glass"]) {
      if (g.IsScalar()) {
        p.through_glass = r_.boolean(n, "through_glass", false, "photometric");
      } else {
        r_.check_keys(g, "photometric.through_glass",
                      {"transmittance", "tint", "reflection", "reflection_color"});
        p.through_glass = true;
        const char* ctx = "photometric.through_glass";
        p.glass_transmittance = static_cast<float>(r_.number(g, "transmittance", p.glass_transmittance, 0, 1, ctx));
        p.glass_tint = r_.color(g, "tint", p.glass_tint, ctx);
        p.glass_reflection = static_cast<float>(r_.number(g, "reflection", p.glass_reflection, 0, 1, ctx));
        p.glass_reflection_color = r_.color(g, "reflection_color", p.glass_reflection_color, ctx);
      }
    }
  }

  void parse_water(const YAML::Node& n) {
    r_.check_keys(n, "water", {"surface_z", "density", "air_pressure", "underwater_look", "flat_port_refraction",
                               "refractive_index", "pressure"});
    Water& w = scene_.water;
    w.present = true;
    w.surface_z = r_.number(n, "surface_z", 0, -1e6, 1e6, "water");
    w.density = r_.positive(n, "density", w.density, "water");
    w.air_pressure = r_.positive(n, "air_pressure", w.air_pressure, "water");
    const std::string look = r_.string(n, "underwater_look", "everywhere", "water");
    if (look != "everywhere" && look != "below_surface")
      r_.fail(n["underwater_look"], "water.underwater_look must be everywhere or below_surface, not '" + look + "'");
    w.look_below_surface_only = look == "below_surface";
    w.flat_port_refraction = r_.boolean(n, "flat_port_refraction", false, "water");
    w.refractive_index = r_.number(n, "refractive_index", w.refractive_index, 1.0, 3.0, "water");
    if (const YAML::Node pressure = n["pressure"]) {
      r_.check_keys(pressure, "water.pressure", {"rate_hz", "noise_pa"});
      w.pressure_rate_hz = r_.required_positive(pressure, "rate_hz", "water.pressure");
      w.pressure_noise_pa = r_.number(pressure, "noise_pa", 0, 0, 1e7, "water.pressure");
    }
  }

  void parse_imu(const YAML::Node& n) {
    r_.check_keys(n, "imu", {"angle_noise_deg", "gyro_noise", "accel_noise", "rate_hz", "pose", "gyro_bias",
                             "accel_bias"});
    ImuNoise& i = scene_.imu_noise;
    i.angle = r_.number(n, "angle_noise_deg", 0, 0, 90, "imu") * kDeg;
    i.gyro = r_.number(n, "gyro_noise", 0, 0, 100, "imu");
    i.accel = r_.number(n, "accel_noise", 0, 0, 100, "imu");
    ImuDesc& d = scene_.imu;
    d.rate_hz = r_.number(n, "rate_hz", 0, 0, 100000, "imu");
    if (const auto p = n["pose"]) {
      d.pose = parse_pose(p, "imu.pose");
      d.posed = true;
    }
    d.gyro_bias = r_.vec3(n, "gyro_bias", d.gyro_bias, "imu");
    d.accel_bias = r_.vec3(n, "accel_bias", d.accel_bias, "imu");
  }

  // --- poses and trajectories --------------------------------------------------------------

  Vec3 angles(const YAML::Node& n, std::string_view context) const {
    const std::string c(context);
    return {r_.number(n, "roll_deg", 0, -1e6, 1e6, c) * kDeg, r_.number(n, "pitch_deg", 0, -1e6, 1e6, c) * kDeg,
            r_.number(n, "yaw_deg", 0, -1e6, 1e6, c) * kDeg};
  }

  // {position, roll_deg, pitch_deg, yaw_deg} or {position, look_at, up}.
  Pose parse_pose(const YAML::Node& n, std::string_view context) const {
    r_.check_keys(n, context, {"position", "roll_deg", "pitch_deg", "yaw_deg", "look_at", "up"});
    Pose pose;
    pose.translation = r_.vec3(n, "position", {}, context);
    if (const auto target = n["look_at"]) {
      if (n["roll_deg"] || n["pitch_deg"] || n["yaw_deg"])
        r_.fail(target, std::string(context) + ": give either look_at or roll/pitch/yaw, not both");
      const Vec3 forward = r_.vec3(target, std::string(context) + ".look_at") - pose.translation;
      if (norm(forward) == 0) r_.fail(target, std::string(context) + ".look_at equals the position");
      const Vec3 up = r_.vec3(n, "up", {0, 0, 1}, context);
      const Vec3 x = normalized(forward);
      const Vec3 y = cross(up, x);
      if (norm(y) < 1e-9)
        r_.fail(target, std::string(context) +
                            ": looking along 'up'; give an 'up' vector that is not parallel to the view");
      const Vec3 yn = normalized(y);
      pose.rotation = Mat3::from_columns(x, yn, cross(x, yn));
    } else {
      if (n["up"]) r_.fail(n["up"], std::string(context) + ".up only goes with look_at");
      const Vec3 a = angles(n, context);
      pose.rotation = rotation_from_rpy(a.x, a.y, a.z);
    }
    return pose;
  }

  // The pose of an entity: `pose:` or `trajectory:` (not both); neither = identity.
  Trajectory parse_placement(const YAML::Node& owner, std::string_view context, int frames) const {
    const auto pose = owner["pose"];
    const auto trajectory = owner["trajectory"];
    if (pose && trajectory) r_.fail(trajectory, std::string(context) + ": give either pose or trajectory, not both");
    if (trajectory) return parse_trajectory(trajectory, std::string(context) + ".trajectory", frames);
    Trajectory t;
    if (pose) t.pose = parse_pose(pose, std::string(context) + ".pose");
    return t;
  }

  Trajectory parse_trajectory(const YAML::Node& n, const std::string& context, int frames) const {
    r_.expect_map(n, context);
    const auto type_node = n["type"];
    if (!type_node) r_.fail(n, context + " needs a 'type' (waypoints, circle, random or sequence)");
    const std::string type = type_node.Scalar();
    Trajectory t;
    if (type == "waypoints") {
      r_.check_keys(n, context, {"type", "points", "wobble"});
      parse_waypoints(n, context, t);
    } else if (type == "circle") {
      r_.check_keys(n, context, {"type", "center", "radius", "turns", "period_s", "start_deg", "facing",
                                 "roll_deg", "pitch_deg", "yaw_deg", "wobble"});
      parse_circle(n, context, frames, t);
    } else if (type == "random") {
      r_.check_keys(n, context, {"type", "min", "max", "seed", "hold_frames", "yaw_deg", "roll_deg",
                                 "pitch_deg", "wobble"});
      parse_random(n, context, t);
    } else if (type == "sequence") {
      r_.check_keys(n, context, {"type", "segments", "wobble"});
      parse_sequence(n, context, t);
    } else {
      r_.fail(type_node, "unknown trajectory type '" + type + "' in " + context +
                             " (expected waypoints, circle, random or sequence)");
    }
    if (const auto w = n["wobble"]) {
      const std::string c = context + ".wobble";
      r_.check_keys(w, c, {"roll_deg", "pitch_deg", "yaw_deg", "period_s"});
      t.wobble_amplitude = angles(w, c);
      if (!w["period_s"]) r_.fail(w, c + " needs 'period_s'");
      t.wobble_period_s = r_.positive(w, "period_s", 1, c);
    }
    return t;
  }

  void parse_waypoints(const YAML::Node& n, const std::string& context, Trajectory& t) const {
    t.kind = Trajectory::Kind::kWaypoints;
    const auto points = n["points"];
    if (!points || !points.IsSequence() || points.size() == 0)
      r_.fail(points ? points : n, context + " needs 'points', a non-empty list");
    int timed_count = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      const auto p = points[i];
      const std::string c = context + ".points[" + std::to_string(i) + "]";
      Trajectory::Waypoint w;
      if (p.IsSequence()) {
        w.position = r_.vec3(p, c);
      } else {
        r_.check_keys(p, c, {"position", "roll_deg", "pitch_deg", "yaw_deg", "t"});
        w.position = r_.vec3(p, "position", {}, c);
        w.rpy = angles(p, c);
        if (p["t"]) {
          w.time_s = r_.number(p, "t", 0, 0, 1e9, c);
          ++timed_count;
        }
      }
      if (timed_count == 0) w.time_s = static_cast<double>(i);  // one waypoint per frame
      if (i > 0 && timed_count > 0 && w.time_s <= t.waypoints.back().time_s)
        r_.fail(p, c + ".t must be larger than the previous waypoint's");
      t.waypoints.push_back(w);
    }
    if (timed_count != 0 && timed_count != static_cast<int>(points.size()))
      r_.fail(points, context + ": give 't' on every waypoint or on none (then waypoint k is frame k)");
    t.timed = timed_count != 0;
  }

  void parse_circle(const YAML::Node& n, const std::string& context, int frames, Trajectory& t) const {
    t.kind = Trajectory::Kind::kCircle;
    t.center = r_.vec3(n, "center", {}, context);
    t.radius = r_.required_positive(n, "radius", context);
    if (n["turns"] && n["period_s"]) r_.fail(n["period_s"], context + ": give either turns or period_s");
    if (const auto turns = n["turns"]) {
      // `turns` full circles over the frames of this trajectory's scene or segment.
      const double k = r_.number(turns, context + ".turns");
      t.angular_rate = 2.0 * det::kPi * k * scene_.fps / frames;
    } else if (n["period_s"]) {
      t.angular_rate = 2.0 * det::kPi / r_.positive(n, "period_s", 1, context);
    } else {
      r_.fail(n, context + " needs 'turns' or 'period_s'");
    }
    t.start_angle = r_.number(n, "start_deg", 0, -1e6, 1e6, context) * kDeg;
    const std::string facing = r_.string(n, "facing", "fixed", context);
    if (facing == "fixed") t.facing = Trajectory::Facing::kFixed;
    else if (facing == "center") t.facing = Trajectory::Facing::kCenter;
    else if (facing == "outward") t.facing = Trajectory::Facing::kOutward;
    else if (facing == "tangent") t.facing = Trajectory::Facing::kTangent;
    else r_.fail(n["facing"], context + ".facing must be fixed, center, outward or tangent, got '" + facing + "'");
    const Vec3 a = angles(n, context);
    t.pose.rotation = rotation_from_rpy(a.x, a.y, a.z);
  }

  void parse_random(const YAML::Node& n, const std::string& context, Trajectory& t) const {
    t.kind = Trajectory::Kind::kRandom;
    if (!n["min"] || !n["max"]) r_.fail(n, context + " needs 'min' and 'max' corners of the region");
    t.region_min = r_.vec3(n, "min", {}, context);
    t.region_max = r_.vec3(n, "max", {}, context);
    const Vec3 &lo = t.region_min, &hi = t.region_max;
    if (lo.x > hi.x || lo.y > hi.y || lo.z > hi.z) r_.fail(n["max"], context + ": max must be >= min on every axis");
    t.salt = static_cast<std::uint64_t>(r_.integer(n, "seed", 0, 0, 2147483647, context));
    t.hold_frames = r_.integer(n, "hold_frames", 1, 1, 1000000, context);
    if (const auto yaw = n["yaw_deg"]) {
      if (yaw.IsScalar()) {
        t.yaw_min = t.yaw_max = r_.number(yaw, context + ".yaw_deg") * kDeg;
      } else {
        if (!yaw.IsSequence() || yaw.size() != 2) r_.fail(yaw, context + ".yaw_deg must be a number or [min, max]");
        t.yaw_min = r_.number(yaw[0], context + ".yaw_deg") * kDeg;
        t.yaw_max = r_.number(yaw[1], context + ".yaw_deg") * kDeg;
      }
    }
    t.pose.rotation = rotation_from_rpy(r_.number(n, "roll_deg", 0, -1e6, 1e6, context) * kDeg,
                                        r_.number(n, "pitch_deg", 0, -1e6, 1e6, context) * kDeg, 0);
  }

  void parse_sequence(const YAML::Node& n, const std::string& context, Trajectory& t) const {
    t.kind = Trajectory::Kind::kSequence;
    const auto segments = n["segments"];
    if (!segments || !segments.IsSequence() || segments.size() == 0)
      r_.fail(segments ? segments : n, context + " needs 'segments', a non-empty list");
    for (size_t i = 0; i < segments.size(); ++i) {
      const auto s = segments[i];
      const std::string c = context + ".segments[" + std::to_string(i) + "]";
      r_.check_keys(s, c, {"frames", "trajectory", "pose"});
      if (!s["frames"]) r_.fail(s, c + " needs 'frames'");
      Trajectory::Segment segment;
      segment.frames = r_.integer(s, "frames", 1, 1, 100000000, c);
      segment.trajectory = std::make_shared<Trajectory>(parse_placement(s, c, segment.frames));
      t.segments.push_back(segment);
    }
  }

  Mount parse_mount(const YAML::Node& owner, Mount::Kind fallback, std::string_view context,
                    int self_object) const {
    Mount m;
    m.kind = fallback;
    const auto node = owner["mount"];
    if (!node) return m;
    const std::string name = node.Scalar();
    if (name == "world") m.kind = Mount::Kind::kWorld;
    else if (name == "body") m.kind = Mount::Kind::kBody;
    else {
      const int index = scene_.find_object(name);
      if (index < 0 || (self_object >= 0 && index >= self_object))
        r_.fail(node, std::string(context) + ".mount: '" + name +
                          "' is not world, body or an object declared earlier in the file");
      m.kind = Mount::Kind::kObject;
      m.object = index;
    }
    return m;
  }

  // --- objects -----------------------------------------------------------------------------

  void parse_objects(const YAML::Node& list) {
    if (!list.IsSequence()) r_.fail(list, "objects must be a list");
    for (size_t i = 0; i < list.size(); ++i) parse_object(list[i], static_cast<int>(i));
  }

  void parse_object(const YAML::Node& n, int index) {
    const std::string fallback_name = "object" + std::to_string(index);
    r_.expect_map(n, "objects[" + std::to_string(index) + "]");
    Object o;
    o.line = n.Mark().line + 1;
    o.name = r_.string(n, "name", fallback_name, "object");
    const std::string context = "object '" + o.name + "'";
    if (scene_.find_object(o.name) >= 0) r_.fail(n["name"], "duplicate object name '" + o.name + "'");
    const auto type_node = n["type"];
    if (!type_node) r_.fail(n, context + " needs a 'type' (plane, box, sphere or cylinder)");
    const std::string type = type_node.Scalar();
    if (type == "sphere") {
      r_.check_keys(n, context, {"name", "type", "radius", "mount", "pose", "trajectory", "material", "target"});
      o.shape = Object::Shape::kSphere;
      o.radius = r_.required_positive(n, "radius", context);
    } else if (type == "box") {
      r_.check_keys(n, context, {"name", "type", "size", "mount", "pose", "trajectory", "material", "target"});
      o.shape = Object::Shape::kBox;
      if (!n["size"]) r_.fail(n, context + " needs 'size' [x, y, z] (m)");
      const Vec3 size = r_.vec3(n["size"], context + ".size");
      if (!(size.x > 0 && size.y > 0 && size.z > 0)) r_.fail(n["size"], context + ".size must be positive on every axis");
      o.half_size = size * 0.5;
    } else if (type == "cylinder") {
      r_.check_keys(n, context, {"name", "type", "radius", "height", "mount", "pose", "trajectory", "material", "target"});
      o.shape = Object::Shape::kCylinder;
      o.radius = r_.required_positive(n, "radius", context);
      o.half_height = r_.required_positive(n, "height", context) * 0.5;
    } else if (type == "plane") {
      r_.check_keys(n, context, {"name", "type", "extent", "mount", "pose", "trajectory", "material", "target"});
      o.shape = Object::Shape::kPlane;
      o.target = false;
      if (const auto e = n["extent"]) {
        if (!e.IsSequence() || e.size() != 2) r_.fail(e, context + ".extent must be [width, height] (m)");
        const double w = r_.number(e[0], context + ".extent"), h = r_.number(e[1], context + ".extent");
        if (!(w > 0 && h > 0)) r_.fail(e, context + ".extent must be positive");
        o.half_extent_x = w / 2;
        o.half_extent_y = h / 2;
      }
    } else {
      r_.fail(type_node, "unknown object type '" + type + "' for " + context +
                             " (expected plane, box, sphere or cylinder)");
    }
    o.target = r_.boolean(n, "target", o.target, context);
    o.mount = parse_mount(n, Mount::Kind::kWorld, context, index);
    o.trajectory = parse_placement(n, context, scene_.frames);
    o.material.seed = static_cast<std::uint32_t>(det::hash(scene_.seed, 0x7e47u, index));
    if (const auto m = n["material"]) parse_material(m, context + ".material", o.material);
    scene_.objects.push_back(std::move(o));
  }

  void parse_material(const YAML::Node& n, const std::string& context, Material& m) const {
    r_.check_keys(n, context, {"color", "lit", "texture", "marks"});
    m.color = r_.color(n, "color", m.color, context);
    m.lit = r_.boolean(n, "lit", true, context);
    if (const auto t = n["texture"]) {
      const std::string c = context + ".texture";
      r_.check_keys(t, c, {"type", "size", "color2", "scale", "octaves", "amount"});
      const std::string type = r_.string(t, "type", "", c);
      if (type == "solid") m.texture = Material::Texture::kSolid;
      else if (type == "checker") m.texture = Material::Texture::kChecker;
      else if (type == "noise") m.texture = Material::Texture::kNoise;
      else if (type == "checker_noise") m.texture = Material::Texture::kCheckerNoise;
      else
        r_.fail(t["type"] ? t["type"] : t,
                "unknown texture type '" + type + "' in " + c + " (expected solid, checker, noise or checker_noise)");
      m.checker_size = r_.positive(t, "size", m.checker_size, c);
      m.noise_scale = r_.positive(t, "scale", m.noise_scale, c);
      m.octaves = r_.integer(t, "octaves", m.octaves, 1, 8, c);
      m.noise_amount = static_cast<float>(r_.number(t, "amount", m.noise_amount, 0, 1, c));
      m.color2 = r_.color(t, "color2", m.color2, c);
    }
    if (const auto marks = n["marks"]) {
      if (!marks.IsSequence()) r_.fail(marks, context + ".marks must be a list");
      if (marks.size() > static_cast<size_t>(kMaxMarks))
        r_.fail(marks, context + ".marks: at most " + std::to_string(kMaxMarks) + " marks per object");
      for (size_t i = 0; i < marks.size(); ++i) {
        const std::string c = context + ".marks[" + std::to_string(i) + "]";
        r_.check_keys(marks[i], c, {"direction", "angle_deg", "color"});
        Mark mark;
        if (!marks[i]["direction"]) r_.fail(marks[i], c + " needs 'direction' [x, y, z] (object frame)");
        mark.direction = r_.vec3(marks[i]["direction"], c + ".direction");
        if (norm(mark.direction) == 0) r_.fail(marks[i]["direction"], c + ".direction must not be zero");
        mark.direction = normalized(mark.direction);
        const double angle = r_.number(marks[i], "angle_deg", 15, 0, 180, c) * kDeg;
        mark.cos_half_angle = det::cos(angle);
        mark.color = r_.color(marks[i], "color", {1, 0, 0}, c);
        m.marks.push_back(mark);
      }
    }
  }

  // --- rig ---------------------------------------------------------------------------------

  void parse_rig(const YAML::Node& n) {
    r_.check_keys(n, "rig", {"pose", "trajectory", "cameras", "stereo_pairs", "file"});
    scene_.rig_trajectory = parse_placement(n, "rig", scene_.frames);
    parse_cameras_and_pairs(n);
  }

  void parse_cameras_and_pairs(const YAML::Node& n) {
    const auto cameras = n["cameras"];
    if (!cameras || !cameras.IsSequence() || cameras.size() == 0)
      r_.fail(cameras ? cameras : n, "rig needs 'cameras', a non-empty list");
    for (size_t i = 0; i < cameras.size(); ++i) parse_camera(cameras[i], static_cast<int>(i));
    if (const auto pairs = n["stereo_pairs"]) {
      if (!pairs.IsSequence()) r_.fail(pairs, "rig.stereo_pairs must be a list of {left, right}");
      for (size_t i = 0; i < pairs.size(); ++i) parse_pair(pairs[i], "rig.stereo_pairs[" + std::to_string(i) + "]");
    }
  }

  void parse_camera(const YAML::Node& n, int index) {
    r_.expect_map(n, "rig.cameras[" + std::to_string(index) + "]");
    CameraDesc c;
    c.line = n.Mark().line + 1;
    c.name = r_.string(n, "name", "cam" + std::to_string(index), "camera");
    const std::string context = "camera '" + c.name + "'";
    r_.check_keys(n, context, {"name", "intrinsics", "model", "distortion", "fisheye", "mount", "pose", "trajectory", "mono", "gain", "bias"});
    if (scene_.find_camera(c.name) >= 0) r_.fail(n["name"], "duplicate camera name '" + c.name + "'");
    const auto k = n["intrinsics"];
    if (!k) r_.fail(n, context + " has no intrinsics (needs intrinsics: {fx, fy, cx, cy, width, height})");
    const std::string kc = context + ".intrinsics";
    r_.check_keys(k, kc, {"fx", "fy", "cx", "cy", "width", "height"});
    for (const char* key : {"fx", "fy", "cx", "cy", "width", "height"})
      if (!k[key]) r_.fail(k, kc + " needs '" + key + "' (fx, fy, cx, cy in pixels; width, height)");
    CameraModel& m = c.model;
    m.fx = r_.positive(k, "fx", 1, kc);
    m.fy = r_.positive(k, "fy", 1, kc);
    m.width = r_.integer(k, "width", 1, 1, 16384, kc);
    m.height = r_.integer(k, "height", 1, 1, 16384, kc);
    m.cx = r_.number(k, "cx", 0, -1e6, 1e6, kc);
    m.cy = r_.number(k, "cy", 0, -1e6, 1e6, kc);
    const std::string model = r_.string(n, "model", "pinhole", context);
    if (model != "pinhole" && model != "fisheye")
      r_.fail(n["model"], context + ".model is '" + model + "'; expected pinhole (Brown-Conrady `distortion`) or "
                                    "fisheye (equidistant, `fisheye: {k1, k2, k3, k4}`)");
    m.lens = model == "fisheye" ? Lens::kFisheye : Lens::kPinhole;
    if (m.lens == Lens::kFisheye && n["distortion"])
      r_.fail(n["distortion"], context + " is a fisheye: its lens is `fisheye: {k1, k2, k3, k4}`, not `distortion` "
                                         "(Brown-Conrady, for model: pinhole)");
    if (m.lens == Lens::kPinhole && n["fisheye"])
      r_.fail(n["fisheye"], context + ".fisheye needs model: fisheye (the camera is a pinhole)");
    if (const auto d = n["fisheye"]) {
      const std::string fc = context + ".fisheye";
      r_.check_keys(d, fc, {"k1", "k2", "k3", "k4"});
      m.fisheye = {r_.number(d, "k1", 0, -1, 1, fc), r_.number(d, "k2", 0, -1, 1, fc),
                   r_.number(d, "k3", 0, -1, 1, fc), r_.number(d, "k4", 0, -1, 1, fc)};
    }
    if (const auto d = n["distortion"]) {
      const std::string dc = context + ".distortion";
      r_.check_keys(d, dc, {"k1", "k2", "p1", "p2", "k3"});
      m.distortion = {r_.number(d, "k1", 0, -10, 10, dc), r_.number(d, "k2", 0, -10, 10, dc),
                      r_.number(d, "p1", 0, -1, 1, dc), r_.number(d, "p2", 0, -1, 1, dc),
                      r_.number(d, "k3", 0, -10, 10, dc)};
    }
    c.mount = parse_mount(n, Mount::Kind::kBody, context, -1);
    c.trajectory = parse_placement(n, context, scene_.frames);
    c.mono = r_.boolean(n, "mono", false, context);
    c.gain = static_cast<float>(r_.number(n, "gain", 1, 0, 100, context));
    c.bias = static_cast<float>(r_.number(n, "bias", 0, -255, 255, context));
    scene_.cameras.push_back(std::move(c));
  }

  void parse_pair(const YAML::Node& n, const std::string& context) {
    // name and calibration are for pipelines (for_each over a rig's pairs); the sim renders the pair.
    r_.check_keys(n, context, {"left", "right", "name", "calibration"});
    StereoPair p;
    for (const char* side : {"left", "right"}) {
      const auto node = n[side];
      if (!node) r_.fail(n, context + " needs '" + side + "' (a camera name)");
      const int index = scene_.find_camera(node.Scalar());
      if (index < 0) r_.fail(node, context + "." + side + ": no camera named '" + node.Scalar() + "'");
      (std::string_view(side) == "left" ? p.left : p.right) = index;
    }
    const CameraDesc& l = scene_.cameras[p.left];
    const CameraDesc& r = scene_.cameras[p.right];
    const auto fail = [&](const std::string& why) {
      r_.fail(n, context + " (" + l.name + ", " + r.name + ") is not a rectified pair: " + why);
    };
    if (p.left == p.right) fail("left and right are the same camera");
    const CameraModel &a = l.model, &b = r.model;
    if (a.fx != b.fx || a.fy != b.fy || a.cx != b.cx || a.cy != b.cy || a.width != b.width || a.height != b.height)
      fail("intrinsics differ");
    if (a.lens != b.lens) fail("one camera is a fisheye, the other a pinhole");
    if (a.distortion.any() || b.distortion.any()) fail("a rectified pair has no distortion");
    if (!(a.fisheye == b.fisheye)) fail("the fisheyes' k1..k4 differ");
    p.fisheye = a.lens == Lens::kFisheye;
    if (l.mount.kind != r.mount.kind || l.mount.object != r.mount.object) fail("the cameras have different mounts");
    if (l.trajectory.kind != Trajectory::Kind::kStatic || r.trajectory.kind != Trajectory::Kind::kStatic)
      fail("the cameras must have static poses on their mount");
    const Mat3 rl = l.trajectory.pose.rotation * view_from_optical();
    const Mat3 rr = r.trajectory.pose.rotation * view_from_optical();
    const Mat3 relative = rl.transposed() * rr;
    for (int i = 0; i < 9; ++i)
      if (std::abs(relative.m[i] - (i % 4 == 0 ? 1.0 : 0.0)) > 1e-9) fail("the cameras are not parallel");
    // Right camera centre in the left optical frame must be (+B, 0, 0).
    const Vec3 offset = rl.transposed() * (r.trajectory.pose.translation - l.trajectory.pose.translation);
    if (!(offset.x > 0)) fail("the right camera is not to the right of the left one (x of right in left frame <= 0)");
    if (std::abs(offset.y) > 1e-9 || std::abs(offset.z) > 1e-9)
      fail("the baseline is not along the left camera's x axis");
    p.baseline = offset.x;
    scene_.pairs.push_back(p);
  }

  const Reader& r_;
  Scene& scene_;
};

}  // namespace

Scene parse_scene(const std::string& yaml, const std::filesystem::path& file) {
  Reader reader(file);
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    VP_THROW(reader.where(e.mark) << ": YAML syntax error: " << e.msg);
  }
  Scene scene;
  scene.file = file;
  try {
    SceneParser(reader, scene).parse(root);
  } catch (const YAML::Exception& e) {  // e.g. a sequence where a scalar was expected
    VP_THROW(reader.where(e.mark) << ": " << e.msg);
  }
  return scene;
}

Scene load_scene(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) VP_THROW("cannot open scene file '" << file.string() << "'");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), file);
}

}  // namespace visionpipe::sim
