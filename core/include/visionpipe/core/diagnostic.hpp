// visionpipe core: diagnostics, the errors and warnings found in a pipeline before it runs.
//
// Every diagnostic names where it was found (file, line, column from yaml-cpp marks; 1-based, 0 when
// unknown), the node id and the key it is about, and a kind from a fixed list so that tools can
// match on it (`visionpipe validate --format json`).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace visionpipe::core {

struct SourceLoc {
  std::string file;  // pipeline file, or "<command line>" for --set overrides
  int line = 0;      // 1-based; 0 = unknown
  int column = 0;    // 1-based; 0 = unknown
  std::string str() const;  // "file:line:column" (omits unknown parts)
  friend bool operator==(const SourceLoc&, const SourceLoc&) = default;
};

enum class Severity { kError, kWarning };

// The fixed list of diagnostic kinds.
namespace kind {
inline constexpr const char* kYamlSyntax = "yaml_syntax";            // not parseable YAML
inline constexpr const char* kBadStructure = "bad_structure";        // e.g. nodes is not a list
inline constexpr const char* kExtends = "extends";                   // base file missing, loop
inline constexpr const char* kBadOverride = "bad_override";          // --set not node.key=value
inline constexpr const char* kUnknownStage = "unknown_stage";
inline constexpr const char* kUnknownKey = "unknown_key";            // unknown node field or param
inline constexpr const char* kWrongType = "wrong_type";
inline constexpr const char* kOutOfRange = "out_of_range";           // range, enum, checks
inline constexpr const char* kMissingParam = "missing_param";        // required param not set
inline constexpr const char* kMissingInput = "missing_input";        // required input not connected
inline constexpr const char* kUnknownPort = "unknown_port";          // input or referenced output port
inline constexpr const char* kTypeMismatch = "type_mismatch";        // port types differ
inline constexpr const char* kDanglingReference = "dangling_reference";  // input names no node
inline constexpr const char* kDuplicateId = "duplicate_id";
inline constexpr const char* kCycle = "cycle";
inline constexpr const char* kPluginLoad = "plugin_load";
inline constexpr const char* kNoSource = "no_source";                // graph has no source node
inline constexpr const char* kMissingFile = "missing_file";          // input path absent, glob matches nothing
inline constexpr const char* kBadPolicy = "bad_policy";              // input policy, tolerance, queue, array
inline constexpr const char* kMixedTiming = "mixed_timing";          // timed and lockstep sources together
inline constexpr const char* kProfile = "profile";                   // runtime profiles: selector, names, non-reconfigurable
inline constexpr const char* kFrames = "frames";                     // frame tree: form, two parents, cycle, unknown frame
inline constexpr const char* kTopic = "topic";                       // pipelines run together disagree on a topic's type
inline constexpr const char* kVariable = "variable";                 // ${name}: unknown, unset, not closed; bad vars block
// The warning kinds; validation still passes. param_warning: a stage's warn check found something
// worth a look (e.g. a search range that cannot reach the declared working distance). deprecated:
// a stage or parameter written by a former name, which goes in the next release.
inline constexpr const char* kParamWarning = "param_warning";
inline constexpr const char* kDeprecated = "deprecated";
inline constexpr const char* kSubgraph = "subgraph";                 // subgraph file missing, loop, not one
}  // namespace kind

struct Diagnostic {
  Severity severity = Severity::kError;
  std::string kind;
  SourceLoc loc;
  std::string node_id;  // empty when not about one node
  std::string key;      // parameter, port or field name; empty when not about one key
  std::string message;  // what is wrong, expected vs actual, and a suggestion when there is one
};

// How many diagnostics a report lists; the rest are counted ("... and 4900 more errors"). The
// parser and validator also stop searching for "did you mean" suggestions past this many.
inline constexpr size_t kMaxListedDiagnostics = 100;

// "file:3:7: error: node 'match', key 'num_disparities': message [kind]"
std::string format_diagnostic(const Diagnostic& d);
// The first kMaxListedDiagnostics, one per line, then "... and N more errors" (and warnings).
std::string format_diagnostics(const std::vector<Diagnostic>& ds);
// The first kMaxListedDiagnostics (callers state the totals beside the list).
nlohmann::json diagnostics_to_json(const std::vector<Diagnostic>& ds);
bool has_errors(const std::vector<Diagnostic>& ds);

// The candidate closest to `name` by edit distance, or "" when none is plausibly meant. Names
// longer than kMaxSuggestedName characters get no suggestion (nobody mistypes one that long).
inline constexpr size_t kMaxSuggestedName = 200;
std::string nearest_name(const std::string& name, const std::vector<std::string>& candidates);
// `message` + "; did you mean <suggestion>?" when there is a suggestion.
std::string with_suggestion(std::string message, const std::string& suggestion);

}  // namespace visionpipe::core
