// The `frames:` block of a pipeline file: its form, entry by entry (the tree is checked by
// validate.cpp with the SDK's check_transforms).
#include <algorithm>
#include <array>
#include <cmath>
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
    add(block_loc, "frames", "'frames' must be a list of {child, parent, translation, rpy | rpy_deg | quaternion}");
    return out;
  }
  static const std::vector<std::string> kKeys = {"child", "parent", "translation", "rpy", "rpy_deg", "quaternion", "dynamic"};
  for (const auto& item : block) {
    const SourceLoc at = loc_at(file, item, block_loc);
    if (!item.IsMap()) {
      add(at, "frames", "a frames entry must be a mapping {child: ..., parent: ..., translation: [x, y, z], ...}");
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
