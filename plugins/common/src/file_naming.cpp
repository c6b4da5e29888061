#include "visionpipe/common/file_naming.hpp"

#include <algorithm>

namespace visionpipe::common {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// One "{...}" placeholder of a pattern.
struct Placeholder {
  bool camera = false;  // {camera}; else {index} / {index:0N}
  int width = 0;        // zero-padded width of {index:0N}; 0 = none
  size_t end = 0;       // index after the closing '}'
};

// Parses the placeholder at pattern[open] == '{'. Empty when well-formed, else what is wrong.
std::string parse_placeholder(const std::string& pattern, size_t open, NameFields fields, Placeholder& out) {
  const size_t close = pattern.find('}', open);
  if (close == std::string::npos) return "unclosed '{' at character " + std::to_string(open + 1);
  const std::string inner = pattern.substr(open + 1, close - open - 1);
  out = {};
  out.end = close + 1;
  const bool camera_allowed = fields == NameFields::kIndexAndCamera;
  if (inner == "index") return {};
  if (inner == "camera" && camera_allowed) {
    out.camera = true;
    return {};
  }
  if (inner.rfind("index:", 0) == 0) {
    const std::string spec = inner.substr(6);
    if (spec.size() >= 2 && spec.size() <= 3 && spec[0] == '0' && std::all_of(spec.begin(), spec.end(), is_digit)) {
      out.width = std::stoi(spec);
      if (out.width >= 1 && out.width <= 20) return {};
    }
    return "bad placeholder '{" + inner + "}': only {index:0N} with N in 1..20";
  }
  return "unknown placeholder '{" + inner + "}' (use " +
         (camera_allowed ? std::string("{index}, {index:06} or {camera}") : std::string("{index} or {index:06}")) + ")";
}

}  // namespace

std::string file_name_pattern_problem(const std::string& pattern, NameFields fields) {
  if (pattern.empty()) return "must not be empty";
  if (pattern.find('/') != std::string::npos)
    return "must be a file name without '/', got '" + pattern + "' (set `directory` for folders)";
  bool has_index = false;
  for (size_t i = 0; i < pattern.size();) {
    if (pattern[i] == '}') return "unmatched '}' at character " + std::to_string(i + 1);
    if (pattern[i] != '{') {
      ++i;
      continue;
    }
    Placeholder placeholder;
    if (std::string problem = parse_placeholder(pattern, i, fields, placeholder); !problem.empty()) return problem;
    has_index = has_index || !placeholder.camera;
    i = placeholder.end;
  }
  // Without the index every frame would overwrite the same file.
  if (!has_index) return "must contain {index} (or {index:06}), else every frame overwrites the same file";
  return {};
}

std::string expand_file_name(const std::string& pattern, std::uint64_t index, const std::string& camera) {
  std::string out;
  for (size_t i = 0; i < pattern.size();) {
    if (pattern[i] != '{') {
      out += pattern[i++];
      continue;
    }
    Placeholder placeholder;
    if (std::string problem = parse_placeholder(pattern, i, NameFields::kIndexAndCamera, placeholder);
        !problem.empty())
      VP_THROW("file name pattern '" << pattern << "': " << problem);
    if (placeholder.camera) {
      out += camera;
    } else {
      std::string digits = std::to_string(index);
      if (static_cast<int>(digits.size()) < placeholder.width)
        digits.insert(0, static_cast<size_t>(placeholder.width) - digits.size(), '0');
      out += digits;
    }
    i = placeholder.end;
  }
  return out;
}

std::string stem_pattern_problem(const std::string& pattern) {
  return file_name_pattern_problem(pattern, NameFields::kIndex);
}

std::string expand_stem(const std::string& pattern, std::uint64_t index) { return expand_file_name(pattern, index); }

ValueCheck stem_pattern_check() {
  return {"file name stem with {index}", [](const ParamValue& v) -> std::string {
            if (auto* s = std::get_if<std::string>(&v)) return stem_pattern_problem(*s);
            return {};
          }};
}

}  // namespace visionpipe::common
