// Matching metric keys against declared names and patterns (see visionpipe/core/metrics.hpp).
#include "visionpipe/core/metrics.hpp"

#include <algorithm>
#include <cctype>
#include <set>

namespace visionpipe::core {

namespace {

enum class PlaceholderKind { kInteger, kText };

struct Segment {
  std::string literal;  // when not a placeholder
  bool placeholder = false;
  std::string name;
  PlaceholderKind kind = PlaceholderKind::kInteger;
};

// Splits a pattern into literals and placeholders; nullopt with `problem` set when malformed.
std::optional<std::vector<Segment>> parse_pattern(std::string_view pattern, std::string* problem = nullptr) {
  const auto fail = [&](std::string why) -> std::optional<std::vector<Segment>> {
    if (problem) *problem = std::move(why);
    return std::nullopt;
  };
  std::vector<Segment> segments;
  size_t i = 0;
  while (i < pattern.size()) {
    if (pattern[i] == '}') return fail("'}' without '{'");
    if (pattern[i] != '{') {
      const size_t next = pattern.find_first_of("{}", i);
      const size_t end = next == std::string_view::npos ? pattern.size() : next;
      Segment literal;
      literal.literal = std::string(pattern.substr(i, end - i));
      segments.push_back(std::move(literal));
      i = end;
      continue;
    }
    const size_t close = pattern.find('}', i);
    if (close == std::string_view::npos) return fail("placeholder '{' is not closed");
    std::string body(pattern.substr(i + 1, close - i - 1));
    Segment s;
    s.placeholder = true;
    if (const size_t colon = body.find(':'); colon != std::string::npos) {
      const std::string kind = body.substr(colon + 1);
      if (kind == "text") s.kind = PlaceholderKind::kText;
      else if (kind != "int") return fail("placeholder kind '" + kind + "' is neither int nor text");
      body.resize(colon);
    }
    if (body.empty() || body.find('{') != std::string::npos) return fail("a placeholder needs a name, e.g. {frame}");
    s.name = std::move(body);
    // Two placeholders side by side could split a key either way.
    if (!segments.empty() && segments.back().placeholder)
      return fail("placeholders {" + segments.back().name + "} and {" + s.name + "} need text between them");
    segments.push_back(std::move(s));
    i = close + 1;
    if (segments.back().kind == PlaceholderKind::kInteger && i < pattern.size() &&
        std::isdigit(static_cast<unsigned char>(pattern[i])))
      return fail("a digit right after the integer placeholder {" + segments.back().name + "} would be read as part of it");
  }
  return segments;
}

// Backtracking over the (few, short) segments: a text placeholder may be followed by a literal
// that also occurs inside the name it stands for.
bool match_from(const std::vector<Segment>& segments, size_t s, std::string_view key, size_t k,
                MetricPlaceholders& values) {
  if (s == segments.size()) return k == key.size();
  const Segment& seg = segments[s];
  if (!seg.placeholder) {
    if (key.substr(k, seg.literal.size()) != seg.literal) return false;
    return match_from(segments, s + 1, key, k + seg.literal.size(), values);
  }
  size_t first = k;  // the placeholder's text is key[k, end)
  if (seg.kind == PlaceholderKind::kInteger) {
    if (first < key.size() && key[first] == '-') ++first;
    size_t end = first;
    while (end < key.size() && std::isdigit(static_cast<unsigned char>(key[end]))) ++end;
    if (end == first) return false;
    // Digits are taken greedily, so a literal right after an integer placeholder must not start
    // with a digit (metric_spec_problems says so).
    values[seg.name] = std::string(key.substr(k, end - k));
    if (match_from(segments, s + 1, key, end, values)) return true;
    values.erase(seg.name);
    return false;
  }
  for (size_t end = key.size(); end > k; --end) {
    values[seg.name] = std::string(key.substr(k, end - k));
    if (match_from(segments, s + 1, key, end, values)) return true;
  }
  values.erase(seg.name);
  return false;
}

}  // namespace

bool metric_name_matches(std::string_view pattern, std::string_view key, MetricPlaceholders* values) {
  if (pattern.find('{') == std::string_view::npos) return pattern == key;
  const auto segments = parse_pattern(pattern);
  if (!segments) return false;
  MetricPlaceholders found;
  if (!match_from(*segments, 0, key, 0, found)) return false;
  if (values) *values = std::move(found);
  return true;
}

std::optional<MetricMatch> find_metric_spec(const std::vector<MetricSpec>& specs, std::string_view key) {
  for (const MetricSpec& spec : specs)
    if (spec.name == key) return MetricMatch{&spec, {}};
  for (const MetricSpec& spec : specs) {
    if (spec.name.find('{') == std::string::npos) continue;
    MetricMatch m;
    if (metric_name_matches(spec.name, key, &m.placeholders)) {
      m.spec = &spec;
      return m;
    }
  }
  return std::nullopt;
}

bool metric_has_placeholder(std::string_view pattern, std::string_view placeholder) {
  const auto segments = parse_pattern(pattern);
  if (!segments) return false;
  return std::any_of(segments->begin(), segments->end(),
                     [&](const Segment& s) { return s.placeholder && s.name == placeholder; });
}

std::vector<std::string> undeclared_metrics(const std::vector<MetricSpec>& specs, const Metrics& metrics) {
  std::vector<std::string> out;
  for (const auto& [key, value] : metrics.values)
    if (!find_metric_spec(specs, key)) out.push_back(key);
  return out;  // std::map keys: already sorted
}

std::string undeclared_metrics_message(const std::string& stage, const std::string& node_id,
                                       const std::vector<MetricSpec>& specs, const Metrics& metrics) {
  const std::vector<std::string> undeclared = undeclared_metrics(specs, metrics);
  if (undeclared.empty()) return {};
  std::string keys, declared;
  for (size_t i = 0; i < undeclared.size(); ++i) keys += (i ? "', '" : "'") + undeclared[i];
  keys += "'";
  for (size_t i = 0; i < specs.size(); ++i) declared += (i ? ", " : "") + specs[i].name;
  return "stage " + stage + " (node '" + node_id + "') reported metric" + (undeclared.size() == 1 ? " " : "s ") +
         keys + ", which its contract does not declare (declared: " + (declared.empty() ? "none" : declared) +
         "); add Contract::metric(...) for " + (undeclared.size() == 1 ? "it" : "them") + " in the stage's contract()";
}

std::vector<std::string> metric_spec_problems(const std::vector<MetricSpec>& specs) {
  std::vector<std::string> problems;
  std::set<std::string> seen;
  for (const MetricSpec& spec : specs) {
    if (spec.name.empty()) {
      problems.push_back("a metric has an empty name");
      continue;
    }
    if (!seen.insert(spec.name).second) problems.push_back("metric '" + spec.name + "' is declared twice");
    std::string problem;
    if (!parse_pattern(spec.name, &problem)) problems.push_back("metric '" + spec.name + "': " + problem);
  }
  return problems;
}

}  // namespace visionpipe::core
