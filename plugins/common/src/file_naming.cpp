#include "visionpipe/common/file_naming.hpp"

#include <cstdio>

namespace visionpipe::common {
namespace {

// Finds the next "{index...}" placeholder from `from`; returns npos when none. `width` is the
// padding (0 = none), `length` the placeholder's length; `problem` set when malformed.
size_t find_placeholder(const std::string& p, size_t from, int& width, size_t& length, std::string& problem) {
  const size_t open = p.find('{', from);
  if (open == std::string::npos) return open;
  const size_t close = p.find('}', open);
  if (close == std::string::npos) {
    problem = "unclosed '{' at character " + std::to_string(open + 1);
    return std::string::npos;
  }
  const std::string inner = p.substr(open + 1, close - open - 1);
  length = close - open + 1;
  width = 0;
  if (inner == "index") return open;
  if (inner.rfind("index:0", 0) == 0 && inner.size() > 7 && inner.size() <= 9) {
    const std::string digits = inner.substr(7);
    if (digits.find_first_not_of("0123456789") == std::string::npos) {
      width = std::stoi(digits);
      if (width >= 1 && width <= 20) return open;
    }
  }
  problem = "unknown placeholder '{" + inner + "}' (use {index} or {index:06})";
  return std::string::npos;
}

}  // namespace

std::string stem_pattern_problem(const std::string& pattern) {
  if (pattern.empty()) return "must not be empty";
  if (pattern.find('/') != std::string::npos) return "is a file name stem, without '/' (set `directory` for folders)";
  bool has_index = false;
  std::string problem;
  for (size_t pos = 0;;) {
    int width = 0;
    size_t length = 0;
    const size_t at = find_placeholder(pattern, pos, width, length, problem);
    if (!problem.empty()) return problem;
    if (at == std::string::npos) break;
    has_index = true;
    pos = at + length;
  }
  if (!has_index) return "must contain {index} (or {index:06}), else every frame overwrites the same file";
  return {};
}

std::string expand_stem(const std::string& pattern, std::uint64_t index) {
  std::string out;
  std::string problem;
  size_t pos = 0;
  for (;;) {
    int width = 0;
    size_t length = 0;
    const size_t at = find_placeholder(pattern, pos, width, length, problem);
    if (at == std::string::npos) break;
    out += pattern.substr(pos, at - pos);
    std::string number = std::to_string(index);
    if (static_cast<int>(number.size()) < width) number.insert(0, static_cast<size_t>(width) - number.size(), '0');
    out += number;
    pos = at + length;
  }
  out += pattern.substr(pos);
  return out;
}

ValueCheck stem_pattern_check() {
  return {"file name stem with {index}", [](const ParamValue& v) -> std::string {
            if (auto* s = std::get_if<std::string>(&v)) return stem_pattern_problem(*s);
            return {};
          }};
}

}  // namespace visionpipe::common
