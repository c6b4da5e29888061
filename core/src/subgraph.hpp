// Subgraph instances: a subgraph file's nodes copied once per instance, ids prefixed, `input.<name>`
// and $param replaced by what the instance connects and sets (the file itself is read by the
// pipeline loader, pipeline.cpp).
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "visionpipe/core/pipeline.hpp"

namespace visionpipe::core::internal {

struct SubgraphDef {
  std::string file;  // as named in diagnostics
  std::vector<std::pair<std::string, SourceLoc>> inputs;
  std::map<std::string, std::optional<ParamSetting>> params;  // nullopt: required
  SourceLoc params_loc;
  std::map<std::string, InputSource> outputs;                 // name -> inner node's port
  std::vector<NodeDecl> nodes;                                // nested subgraphs already expanded
};

// (kind, where, node id, key, message)
using Report = std::function<void(const char*, SourceLoc, std::string, std::string, std::string)>;

// Whether a parameter value refers to a subgraph parameter ($name, or $$ for a dollar sign).
bool has_subgraph_reference(const std::string& text);

// The instances of a subgraph node: one (the node's id) or one per `for_each` entry (id + index),
// each with the node's params and inputs overlaid by the entry's.
std::vector<SubgraphInstance> subgraph_instances(const NodeDecl& node, std::vector<std::string>& ids);

// Appends the instance's nodes to `out` and its outputs to `outputs` ("pair0.points" -> inner
// port). Every mistake is reported (parameters and inputs the subgraph does not declare, required
// ones missing, `input.x` it does not have, a read of a node outside it, an unknown ${name}).
void instantiate_subgraph(const SubgraphDef& def, const std::string& instance_id, const SubgraphInstance& instance,
                          std::vector<NodeDecl>& out, std::map<std::string, InputSource>& outputs,
                          const Report& report);

// Every reference to an instance's output ("pair0.points") becomes a reference to the inner port
// it names; `instances` maps instance ids to their subgraph file (for messages).
void resolve_subgraph_outputs(std::vector<NodeDecl>& nodes, const std::map<std::string, InputSource>& outputs,
                              const std::map<std::string, std::string>& instances, const Report& report);

}  // namespace visionpipe::core::internal
