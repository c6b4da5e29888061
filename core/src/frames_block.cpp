// The `frames:` block of a pipeline file: its form, entry by entry (the tree is checked by
// validate.cpp with the SDK's check_transforms).
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>

#include "visionpipe/core/pipeline.hpp"
#include "visionpipe/core/validate.hpp"

namespace visionpipe::core {

namespace {

constexpr double kDegree = M_PI / 180.0;
// How far from 1 a written quaternion's norm may be (four digits written by hand); it is normalised.
constexpr double kQuaternionNormTolerance = 1e-3;

SourceLoc loc_at(const std::string& file, const YAML::Node& node, const SourceLoc& fallback) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return fallback;
  return {file, mark.line + 1, mark.column + 1};
}

// The optical frame (OpenCV: x right, y down, z forward) of a camera whose view frame looks along
// +x with z up (sim.scene's convention, README "Frame tree"): optical x = -view y, optical y =
// -view z, optical z = view x. Columns: the optical axes in the view frame.
const cv::Matx33d kViewFromOptical(0, 0, 1, -1, 0, 0, 0, -1, 0);

// `{rig: file, parent: body, prefix: ""}`: one static entry per camera of a rig file (sim.scene's
// layout), the camera's optical frame (named prefix + the camera's name: one rig file serves every
// robot that carries it, as sim.scene's frame_prefix does) on `parent` at its pose: translation =
// pose.position, rotation = Rz(yaw) Ry(pitch) Rx(roll) (degrees) times the view-to-optical turn.
// A camera mounted elsewhere than the body, on a trajectory or posed by look_at is refused (write
// its frame by hand).
void add_rig_cameras(const YAML::Node& item, const SourceLoc& at, const std::string& file,
                     const std::function<void(SourceLoc, std::string, std::string)>& add, std::vector<FrameEntry>& out) {
  for (const auto& field : item)
    if (const std::string key = field.first.IsScalar() ? field.first.Scalar() : "";
        key != "rig" && key != "parent" && key != "prefix")
      add(loc_at(file, field.first, at), key,
          with_suggestion("frames entry of a rig: unknown key '" + key + "' (expected rig, parent, prefix)",
                          nearest_name(key, {"rig", "parent", "prefix"})));
  if (item["prefix"] && !item["prefix"].IsScalar()) {
    add(loc_at(file, item["prefix"], at), "prefix", "frames entry: 'prefix' is text put before each camera's name");
    return;
  }
  const std::string prefix = item["prefix"] ? item["prefix"].Scalar() : "";
  const YAML::Node rig_key = item["rig"];
  if (!rig_key.IsScalar() || rig_key.Scalar().empty()) {
    add(loc_at(file, rig_key, at), "rig", "frames entry: 'rig' names a rig file");
    return;
  }
  const std::string parent = item["parent"] && item["parent"].IsScalar() ? item["parent"].Scalar() : "body";
  const std::filesystem::path written = rig_key.Scalar();
  const std::filesystem::path path =
      written.is_absolute() ? written : (std::filesystem::path(file).parent_path() / written).lexically_normal();
  const std::string display = path.string();
  std::error_code ec;
  constexpr std::uintmax_t kMaxRigBytes = 1u << 20;
  if (!std::filesystem::is_regular_file(path, ec) || std::filesystem::file_size(path, ec) > kMaxRigBytes) {
    add(loc_at(file, rig_key, at), "rig", "frames entry: cannot read rig file '" + display + "' (no such file, or over 1 MB)");
    return;
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    add({display, e.mark.line + 1, e.mark.column + 1}, "rig", "invalid YAML in rig file: " + e.msg);
    return;
  }
  const YAML::Node cameras = root.IsMap() && root["rig"].IsMap() ? root["rig"]["cameras"] : YAML::Node();
  if (!cameras.IsSequence()) {
    add(loc_at(file, rig_key, at), "rig", "'" + display + "' is not a rig file: it needs 'rig:' with 'cameras'");
    return;
  }
  for (size_t i = 0; i < cameras.size(); ++i) {
    const YAML::Node camera = cameras[i];
    const SourceLoc camera_loc = loc_at(display, camera, {display, 0, 0});
    const std::string name =
        camera.IsMap() && camera["name"] && camera["name"].IsScalar() ? camera["name"].Scalar() : "cam" + std::to_string(i);
    // A missing key of a const node is an invalid node, whose IsMap() throws: test it first.
    const YAML::Node pose = camera.IsMap() && camera["pose"] ? camera["pose"] : YAML::Node();
    const bool mounted_elsewhere = camera.IsMap() && camera["mount"] && camera["mount"].IsScalar() &&
                                   camera["mount"].Scalar() != "body";
    if (mounted_elsewhere || (camera.IsMap() && camera["trajectory"]) || (pose.IsMap() && pose["look_at"])) {
      add(camera_loc, "rig", "camera '" + name + "' of rig file '" + display +
                                 "' is not a fixed {position, roll_deg, pitch_deg, yaw_deg} pose on the body: write "
                                 "its frame in 'frames:' by hand");
      continue;
    }
    FrameEntry entry;
    entry.loc = camera_loc;
    entry.decl.origin = camera_loc.str();
    entry.decl.transform.from_frame = prefix + name;
    entry.decl.transform.to_frame = parent;
    double angles[3] = {0, 0, 0};
    try {
      if (pose.IsMap()) {
        if (const YAML::Node p = pose["position"]; p && p.IsSequence() && p.size() == 3)
          entry.decl.transform.translation = {p[0].as<double>(), p[1].as<double>(), p[2].as<double>()};
        const char* keys[3] = {"roll_deg", "pitch_deg", "yaw_deg"};
        for (int k = 0; k < 3; ++k)
          if (pose[keys[k]]) angles[k] = pose[keys[k]].as<double>() * kDegree;
      }
    } catch (const YAML::Exception&) {
      add(camera_loc, "rig", "camera '" + name + "' of rig file '" + display + "': its pose holds a value that is not a number");
      continue;
    }
    entry.decl.transform.rotation = rotation_from_rpy(angles[0], angles[1], angles[2]) * kViewFromOptical;
    out.push_back(std::move(entry));
  }
}

}  // namespace

std::vector<FrameEntry> parse_frames_block(const YAML::Node& block, const std::string& file,
                                           std::vector<Diagnostic>& diagnostics) {
  std::vector<FrameEntry> out;
  const SourceLoc block_loc = loc_at(file, block, {file, 0, 0});
  const auto add = [&](SourceLoc loc, std::string key, std::string message) {
    Diagnostic d;
    d.kind = kind::kFrames;
    d.loc = std::move(loc);
    d.key = std::move(key);
    d.message = std::move(message);
    diagnostics.push_back(std::move(d));
  };
  if (block.IsNull()) return out;
  if (!block.IsSequence()) {
    add(block_loc, "frames",
        "'frames' must be a list of {child, parent, translation, rpy | rpy_deg | quaternion} or {rig, parent}");
    return out;
  }
  static const std::vector<std::string> kKeys = {"child", "parent", "translation", "rpy", "rpy_deg", "quaternion", "dynamic"};
  for (const auto& item : block) {
    const SourceLoc at = loc_at(file, item, block_loc);
    if (!item.IsMap()) {
      add(at, "frames", "a frames entry must be a mapping {child: ..., parent: ..., translation: [x, y, z], ...}");
      continue;
    }
    if (item["rig"]) {
      add_rig_cameras(item, at, file, add, out);
      continue;
    }
    FrameEntry entry;
    entry.loc = at;
    entry.decl.origin = at.str();
    bool ok = true;
    std::optional<cv::Matx33d> rotation;
    std::string rotation_key;
    bool has_translation = false;
    // A list of n numbers, or nullopt (reported).
    const auto numbers = [&](const YAML::Node& value, const std::string& key, size_t n) -> std::optional<std::vector<double>> {
      const SourceLoc vloc = loc_at(file, value, at);
      std::vector<double> v;
      if (value.IsSequence() && value.size() == n) {
        try {
          for (const auto& x : value) v.push_back(x.as<double>());
          return v;
        } catch (const YAML::Exception&) {
        }
      }
      add(vloc, key, "frames entry: '" + key + "' must be a list of " + std::to_string(n) + " numbers");
      return std::nullopt;
    };
    for (const auto& field : item) {
      const std::string key = field.first.IsScalar() ? field.first.Scalar() : std::string();
      const SourceLoc key_loc = loc_at(file, field.first, at);
      const YAML::Node& value = field.second;
      if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end()) {
        add(key_loc, key, with_suggestion("frames entry: unknown key '" + key +
                                              "' (expected child, parent, translation, rpy, rpy_deg, quaternion, dynamic)",
                                          nearest_name(key, kKeys)));
        ok = false;
      } else if (key == "child" || key == "parent") {
        if (!value.IsScalar() || value.Scalar().empty()) {
          add(loc_at(file, value, key_loc), key, "frames entry: '" + key + "' must name a frame");
          ok = false;
          continue;
        }
        (key == "child" ? entry.decl.transform.from_frame : entry.decl.transform.to_frame) = value.Scalar();
      } else if (key == "translation") {
        has_translation = true;
        if (auto v = numbers(value, key, 3)) entry.decl.transform.translation = {(*v)[0], (*v)[1], (*v)[2]};
        else ok = false;
      } else if (key == "dynamic") {
        try {
          entry.decl.dynamic = value.as<bool>();
        } catch (const YAML::Exception&) {
          add(loc_at(file, value, key_loc), key, "frames entry: 'dynamic' must be true or false");
          ok = false;
        }
      } else {
        if (rotation) {
          add(key_loc, key, "frames entry: give one rotation: '" + rotation_key + "' and '" + key + "' are both written");
          ok = false;
          continue;
        }
        rotation_key = key;
        if (key == "quaternion") {
          auto q = numbers(value, key, 4);
          if (!q) {
            ok = false;
            rotation = cv::Matx33d::eye();
            continue;
          }
          const double norm = std::sqrt((*q)[0] * (*q)[0] + (*q)[1] * (*q)[1] + (*q)[2] * (*q)[2] + (*q)[3] * (*q)[3]);
          if (std::isfinite(norm) && std::abs(norm - 1.0) > kQuaternionNormTolerance) {
            add(loc_at(file, value, key_loc), key,
                "frames entry: 'quaternion' [x, y, z, w] must have length 1, got " + readable_number(norm));
            ok = false;
            rotation = cv::Matx33d::eye();
            continue;
          }
          rotation = rotation_from_quaternion((*q)[0] / norm, (*q)[1] / norm, (*q)[2] / norm, (*q)[3] / norm);
        } else {
          auto a = numbers(value, key, 3);
          if (!a) {
            ok = false;
            rotation = cv::Matx33d::eye();
            continue;
          }
          const double scale = key == "rpy_deg" ? kDegree : 1.0;
          rotation = rotation_from_rpy((*a)[0] * scale, (*a)[1] * scale, (*a)[2] * scale);
        }
      }
    }
    for (const char* key : {"child", "parent"})
      if (!item[key]) {
        add(at, key, std::string("frames entry: '") + key + "' is missing");
        ok = false;
      }
    if (entry.decl.dynamic && (rotation || has_translation)) {
      add(at, "dynamic", "frames entry '" + entry.decl.transform.from_frame + "' -> '" + entry.decl.transform.to_frame +
                             "' is dynamic (a stage gives its value at run time): it takes no translation or rotation");
      ok = false;
    }
    if (rotation) entry.decl.transform.rotation = *rotation;
    if (ok) out.push_back(std::move(entry));
  }
  return out;
}

}  // namespace visionpipe::core
