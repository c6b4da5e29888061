// Test helper: builds a core::ValidatedPipeline by hand, without the YAML parser and validator,
// so executor tests exercise the executor alone. Parameters not given take their declared
// defaults; a mistake in the test itself (unknown stage, parameter or producer) throws
// std::logic_error.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include <visionpipe/core/registry.hpp>
#include <visionpipe/core/validate.hpp>

namespace visionpipe_test {

class PipelineBuilder {
 public:
  explicit PipelineBuilder(const visionpipe::core::Registry& registry, std::string name = "test")
      : registry_(registry) {
    pipeline_.name = std::move(name);
  }

  // inputs: input port -> "producer_id.output_port"
  PipelineBuilder& node(const std::string& id, const std::string& stage,
                        const std::map<std::string, visionpipe::ParamValue>& params = {},
                        const std::map<std::string, std::string>& inputs = {}) {
    const visionpipe::core::StageEntry* entry = registry_.find_stage(stage);
    if (!entry) throw std::logic_error("test pipeline: unknown stage '" + stage + "'");
    visionpipe::core::ResolvedNode node;
    node.id = id;
    node.stage = entry;
    for (const visionpipe::ParamSpec& spec : entry->info.contract.params)
      node.params.set(spec.name, spec.default_value);
    for (const auto& [key, value] : params) {
      if (!node.params.all().count(key))
        throw std::logic_error("test pipeline: stage '" + stage + "' has no parameter '" + key + "'");
      node.params.set(key, value);
    }
    for (const auto& [port, source] : inputs) {
      const auto dot = source.find('.');
      if (dot == std::string::npos)
        throw std::logic_error("test pipeline: input '" + source + "' is not node.port");
      visionpipe::core::ResolvedInput in;
      in.port = port;
      in.from_node = index_of(source.substr(0, dot));
      in.from_port = source.substr(dot + 1);
      node.inputs.push_back(std::move(in));
    }
    pipeline_.nodes.push_back(std::move(node));
    return *this;
  }

  const visionpipe::core::ValidatedPipeline& pipeline() const { return pipeline_; }

 private:
  size_t index_of(const std::string& id) const {
    for (size_t i = 0; i < pipeline_.nodes.size(); ++i)
      if (pipeline_.nodes[i].id == id) return i;
    throw std::logic_error("test pipeline: no node '" + id + "' before this one");
  }

  const visionpipe::core::Registry& registry_;
  visionpipe::core::ValidatedPipeline pipeline_;
};

}  // namespace visionpipe_test
