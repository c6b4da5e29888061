// visionpipe core: checking a pipeline document against the stages' contracts.
//
// Everything is checked before any stage is constructed or any file opened: unknown stage, unknown
// key (with the nearest valid name), wrong type, value out of range or not among the choices,
// failed value checks and cross-parameter checks (and, as warnings that do not fail validation, the
// stages' warn checks), an input file that does not exist or a glob that matches nothing (see
// ValidateOptions::check_input_files), missing required parameter or input, an input
// that names no node (dangling) or no port, an input connected to a port of another type,
// duplicate ids, cycles, no source; runtime profiles: every profile's settings (unknown node or
// parameter, a parameter the stage does not declare reconfigurable, each value as above, the
// stage's cross checks on the profile's whole set), the profile names, the selector's output (a
// scalar, not downstream of a node it reconfigures). All problems are reported, not just the first.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "visionpipe/core/diagnostic.hpp"
#include "visionpipe/core/pipeline.hpp"
#include "visionpipe/core/registry.hpp"

namespace visionpipe::core {

struct ResolvedInput {
  std::string port;       // input port of this node (an array port has one entry per connection,
                          // in the order written)
  size_t from_node = 0;   // index into ValidatedPipeline::nodes
  std::string from_port;  // output port of that node
  std::optional<size_t> from_element;  // element of an array output
  InputPolicy policy;     // the contract's, or the pipeline's override
  size_t queue_capacity = kDefaultInputQueueCapacity;
};

struct ResolvedNode {
  std::string id;
  const StageEntry* stage = nullptr;
  ParamValues params;  // complete: defaults filled, paths absolute
  std::vector<ResolvedInput> inputs;
  SourceLoc loc;
};

// The runtime profiles, checked: every profile's values for every node some profile sets.
struct ResolvedProfiles {
  std::vector<std::string> names;  // in file order
  size_t default_profile = 0;      // index into names: in effect from the first frame
  // The selector, when there is one: node (index into ValidatedPipeline::nodes) and scalar output.
  std::optional<size_t> selector_node;
  std::string selector_port;
  std::optional<size_t> selector_element;
  double threshold = 0.0, hysteresis = 0.0;
  size_t above = 0, below = 0;     // indices into names
  std::vector<size_t> nodes;       // the nodes some profile sets (indices into ValidatedPipeline::nodes)
  // values[p][k]: node nodes[k]'s complete parameters in profile p (its own, the profile's over them).
  std::vector<std::vector<ParamValues>> values;
};

struct ValidatedPipeline {
  std::string name;
  std::string description;
  std::filesystem::path file;
  std::vector<ResolvedNode> nodes;  // topological order: producers before consumers
  // Every source is timed (Contract::timed_source): the executor replays sources in timestamp
  // order. Otherwise lockstep: one call of every source per frame.
  bool timed = false;
  // `profiles:`; the nodes' params are those of the default profile.
  std::optional<ResolvedProfiles> profiles;
  // The `frames:` block, checked (a tree): what the executor builds the stages' FrameTree from.
  std::vector<TransformDecl> frames;
};

struct ValidateOptions {
  std::filesystem::path output_dir = ".";  // base of relative output_path parameters
  // Input paths (kPath, kPathList) must exist and globs match, unless the stage marks the
  // parameter may_not_exist; off to validate a pipeline for another machine (--no-file-checks).
  bool check_input_files = true;
};

struct ValidationResult {
  ValidatedPipeline pipeline;            // meaningful only when ok()
  std::vector<Diagnostic> diagnostics;   // parse diagnostics are included
  std::vector<VariableValue> variables;  // the ${name} variables the files used (ParseResult)
  bool ok() const { return !has_errors(diagnostics); }
};

ValidationResult validate_pipeline(const ParseResult& parsed, const Registry& registry,
                                   const ValidateOptions& options = {});

// The checks validate_pipeline makes of one node's parameters, for callers that check one node
// (the one-stage test harness): unknown keys, each value, required ones, defaults, then the
// stage's cross-parameter checks (errors and warnings). `pipeline_dir` resolves relative path
// defaults; written paths resolve against their setting's base_dir. With check_input_files, an
// input path (kPath, kPathList) that names nothing is a missing_file error.
struct NodeParamsResult {
  ParamValues values;  // complete when there is no error
  std::vector<Diagnostic> diagnostics;
};
NodeParamsResult validate_node_params(const NodeDecl& node, const StageEntry& entry,
                                      const std::filesystem::path& pipeline_dir,
                                      const std::filesystem::path& output_dir,
                                      bool check_input_files = true);

// The frame tree of a `frames:` block: each problem of the tree (a frame with two parents, a
// cycle, a non-finite value, a matrix that is not a rotation) as a `frames` diagnostic at its
// entry, naming the frames. The tree, or nullopt when there was a problem.
std::optional<FrameTree> validate_frames(const std::vector<FrameEntry>& frames, std::vector<Diagnostic>& diagnostics);

// A node's frame_name parameters (ParamBuilder::frame_name) against the tree: a frame the tree
// does not have is a `frames` error at the value (the node, when it is the default).
void check_frame_params(const NodeDecl& node, const StageEntry& entry, const ParamValues& values,
                        const FrameTree& tree, std::vector<Diagnostic>& diagnostics);

// Decode one YAML value against a parameter spec (type, range, choices, checks; paths resolved
// against base_dir or output_dir). On failure returns nullopt and sets kind and message.
std::optional<ParamValue> decode_param(const ParamSpec& spec, const YAML::Node& value,
                                       const std::filesystem::path& base_dir,
                                       const std::filesystem::path& output_dir,
                                       std::string& error_kind, std::string& error_message);

// A spec's default value, with relative kPath / kPathList defaults resolved against base_dir and
// kOutputPath defaults against output_dir (as decode_param resolves written values).
// A parameter's numeric bounds as validate's messages, `describe` and the stage reference print
// them: "[16, 1024]", ">= 0", "<= 1", or "" when it has none.
std::string format_range(const ParamSpec& spec);

// A number as people read it: plain digits up to 15 significant ones (1000000, not 1e+06). The
// SDK's format_number writes the shortest text that reads back exactly, for files.
std::string readable_number(double value);

ParamValue resolve_default_path(const ParamSpec& spec, const std::filesystem::path& base_dir,
                                const std::filesystem::path& output_dir);

// For messages listing what exists: "a, b, c", or "none" when empty. Shared with the test harness
// so that both word their "(inputs: ...)" lists alike.
std::string join_names(const std::vector<std::string>& names);

// The stage's contract as one node sees it: every port typed by a parameter (PortSpec::type_param)
// has the node's value of it as its type (kAnyPacketType while the parameter is unset).
Contract node_contract(const Contract& contract, const ParamValues& params);

// A topic between processes that one node publishes or subscribes to (Contract::topics): its
// name and packet type, as the node's parameters set them.
struct NodeTopic {
  std::string node_id;
  TopicSpec::Role role = TopicSpec::Role::kPublish;
  std::string topic;
  std::string type;
  SourceLoc loc;  // the node's
};
std::vector<NodeTopic> pipeline_topics(const ValidatedPipeline& pipeline);

// Pipelines that run together (`visionpipe validate a.yaml b.yaml`, `visionpipe launch`): every
// publisher and subscriber of a topic must agree with its first publisher on the packet type (an
// error at the node that differs); a subscription no pipeline publishes is a warning.
std::vector<Diagnostic> check_topics(const std::vector<ValidatedPipeline>& pipelines);

// The names of `ports`, in declaration order.
std::vector<std::string> port_names(const std::vector<PortSpec>& ports);

}  // namespace visionpipe::core
