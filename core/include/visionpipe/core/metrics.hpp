// visionpipe core: matching the metrics a stage reports against the ones its contract declares.
//
// A declared name is the exact key, or a pattern with placeholders: "{frame}" stands for an
// integer (digits, optionally after a '-'), "{mask:text}" for a name (one or more characters).
// "frame{frame}_id{id}_error_mm" matches "frame12_id3_error_mm" with frame = 12, id = 3. The
// executor and the test harness refuse keys no declaration matches; `compare` and its report read
// unit and goal from the declaration a key matches. Nothing here knows any stage's names.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "visionpipe/stage.hpp"
#include "visionpipe/types.hpp"

namespace visionpipe::core {

// Placeholder name -> the text it stood for in a key.
using MetricPlaceholders = std::map<std::string, std::string>;

// Whether `key` is `pattern` with its placeholders filled in (then their values go to `values`).
bool metric_name_matches(std::string_view pattern, std::string_view key, MetricPlaceholders* values = nullptr);

struct MetricMatch {
  const MetricSpec* spec = nullptr;
  MetricPlaceholders placeholders;
};

// The declaration `key` matches: an exact name first, else the first pattern in declaration order.
std::optional<MetricMatch> find_metric_spec(const std::vector<MetricSpec>& specs, std::string_view key);

// Whether the pattern has a placeholder of that name ("frame": one value per frame).
bool metric_has_placeholder(std::string_view pattern, std::string_view placeholder);

// The keys of `metrics` that no declaration matches, sorted.
std::vector<std::string> undeclared_metrics(const std::vector<MetricSpec>& specs, const Metrics& metrics);

// "stage S (node 'N') reported metric 'K', which its contract does not declare (declared: ...);
// add .metric(...) for it to the stage's contract()". Empty when every key is declared.
std::string undeclared_metrics_message(const std::string& stage, const std::string& node_id,
                                       const std::vector<MetricSpec>& specs, const Metrics& metrics);

// Problems of the declarations themselves: an empty or duplicate name, an unclosed or empty
// placeholder, an unknown placeholder kind, two placeholders side by side. One text each.
std::vector<std::string> metric_spec_problems(const std::vector<MetricSpec>& specs);

}  // namespace visionpipe::core
