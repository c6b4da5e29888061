#include "subgraph.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <utility>

#include "visionpipe/core/validate.hpp"

namespace visionpipe::core::internal {

namespace {

// Subgraph messages quote the name they suggest.
std::string suggested(std::string message, const std::string& name, const std::vector<std::string>& candidates) {
  const std::string near = nearest_name(name, candidates);
  return with_suggestion(std::move(message), near.empty() ? near : "'" + near + "'");
}

template <class Map>
std::vector<std::string> keys_of(const Map& map) {
  std::vector<std::string> keys;
  for (const auto& entry : map) keys.push_back(entry.first);
  return keys;
}

std::string listed(const std::vector<std::string>& names) { return names.empty() ? "none" : join_names(names); }

void sync_front(InputBinding& binding) {
  if (binding.sources.empty()) return;
  binding.from_node = binding.sources.front().from_node;
  binding.from_port = binding.sources.front().from_port;
  binding.loc = binding.sources.front().loc;
}

bool starts_name(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool in_name(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

}  // namespace

bool has_subgraph_reference(const std::string& text) {
  for (size_t i = 0; i + 1 < text.size(); ++i)
    if (text[i] == '$' && (text[i + 1] == '$' || starts_name(text[i + 1]))) return true;
  return false;
}

namespace {

// A parameter value with $name in it, for one instance. nullopt: reported.
std::optional<ParamSetting> substituted(const ParamSetting& written, const std::string& key, const SubgraphDef& def,
                                        const std::string& instance_id, const SubgraphInstance& instance,
                                        const std::string& node_id, const Report& report) {
  const std::string text = written.value.Scalar();
  const auto value_of = [&](const std::string& name) -> std::optional<ParamSetting> {
    if (name == "instance") return ParamSetting{YAML::Node(instance_id), written.loc, written.key_loc, written.base_dir};
    if (auto it = instance.params.find(name); it != instance.params.end()) return it->second;
    if (auto it = def.params.find(name); it != def.params.end() && it->second) return *it->second;
    if (!def.params.count(name))
      report(kind::kUnknownKey, written.loc, node_id, key,
             suggested("'$" + name + "' names no parameter of subgraph " + def.file + " (parameters: " +
                           listed(keys_of(def.params)) + ", and $instance)",
                       name, keys_of(def.params)));
    return std::nullopt;  // a required one missing is reported once, for the instance
  };
  // The whole value: the instance's value as written there (any YAML, its own file and line).
  if (text.size() > 1 && text[0] == '$' && starts_name(text[1]) && std::all_of(text.begin() + 1, text.end(), in_name)) {
    std::optional<ParamSetting> value = value_of(text.substr(1));
    if (!value) return std::nullopt;
    return ParamSetting{value->value, value->loc, written.key_loc, value->base_dir};
  }
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '$' || i + 1 == text.size()) {
      out += text[i];
    } else if (text[i + 1] == '$') {  // $$: a dollar sign
      out += '$';
      ++i;
    } else if (!starts_name(text[i + 1])) {
      out += '$';
    } else {
      size_t end = i + 1;
      while (end < text.size() && in_name(text[end])) ++end;
      const std::string name = text.substr(i + 1, end - i - 1);
      std::optional<ParamSetting> value = value_of(name);
      if (!value) return std::nullopt;
      if (!value->value.IsScalar()) {
        report(kind::kBadStructure, value->loc, node_id, key,
               "'$" + name + "' is inside the text '" + text + "', so its value must be a scalar");
        return std::nullopt;
      }
      out += value->value.Scalar();
      i = end - 1;
    }
  }
  return ParamSetting{YAML::Node(out), written.loc, written.key_loc, written.base_dir};
}

// Whether a value, or anything inside a list or mapping, refers to a subgraph parameter.
bool refers(const YAML::Node& value) {
  if (value.IsScalar()) return has_subgraph_reference(value.Scalar());
  if (value.IsSequence())
    return std::any_of(value.begin(), value.end(), [](const YAML::Node& item) { return refers(item); });
  if (value.IsMap())
    for (const auto& entry : value)
      if (refers(entry.second)) return true;
  return false;
}

// A list or mapping with references inside (truth_ids: [$target]): a new value, the written one
// untouched. nullopt: reported.
std::optional<YAML::Node> substituted_collection(const ParamSetting& written, const YAML::Node& value,
                                                 const std::string& key, const SubgraphDef& def,
                                                 const std::string& instance_id, const SubgraphInstance& instance,
                                                 const std::string& node_id, const Report& report) {
  if (value.IsScalar()) {
    if (!has_subgraph_reference(value.Scalar())) return YAML::Node(value.Scalar());
    const ParamSetting item{value, written.loc, written.key_loc, written.base_dir};
    std::optional<ParamSetting> done = substituted(item, key, def, instance_id, instance, node_id, report);
    if (!done) return std::nullopt;
    return done->value;
  }
  if (value.IsSequence()) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (const auto& item : value) {
      std::optional<YAML::Node> done = substituted_collection(written, item, key, def, instance_id, instance, node_id, report);
      if (!done) return std::nullopt;
      out.push_back(*done);
    }
    return out;
  }
  if (value.IsMap()) {
    YAML::Node out(YAML::NodeType::Map);
    for (const auto& entry : value) {
      std::optional<YAML::Node> done =
          substituted_collection(written, entry.second, key, def, instance_id, instance, node_id, report);
      if (!done) return std::nullopt;
      out[entry.first.Scalar()] = *done;
    }
    return out;
  }
  return YAML::Node(value);
}

}  // namespace

std::vector<SubgraphInstance> subgraph_instances(const NodeDecl& node, std::vector<std::string>& ids) {
  std::vector<SubgraphInstance> out;
  ids.clear();
  if (node.for_each.empty()) {
    out.push_back({node.loc, node.params, node.inputs});
    ids.push_back(node.id);
    return out;
  }
  for (size_t k = 0; k < node.for_each.size(); ++k) {
    SubgraphInstance instance{node.for_each[k].loc, node.params, node.inputs};
    // Erase, then insert: assigning a ParamSetting would assign through its YAML::Node.
    for (const auto& [key, setting] : node.for_each[k].params) {
      instance.params.erase(key);
      instance.params.emplace(key, setting);
    }
    for (const auto& [port, binding] : node.for_each[k].inputs) {
      instance.inputs.erase(port);
      instance.inputs.emplace(port, binding);
    }
    out.push_back(std::move(instance));
    ids.push_back(node.id + std::to_string(k));
  }
  return out;
}

void instantiate_subgraph(const SubgraphDef& def, const std::string& instance_id, const SubgraphInstance& instance,
                          std::vector<NodeDecl>& out, std::map<std::string, InputSource>& outputs,
                          const Report& report) {
  std::vector<std::string> input_names;
  for (const auto& [name, loc] : def.inputs) input_names.push_back(name);
  for (const auto& [key, setting] : instance.params)
    if (!def.params.count(key))
      report(kind::kUnknownKey, setting.key_loc, instance_id, key,
             suggested("subgraph " + def.file + " has no parameter '" + key + "' (parameters: " +
                           listed(keys_of(def.params)) + ")",
                       key, keys_of(def.params)));
  for (const auto& [name, setting] : def.params)
    if (!setting && !instance.params.count(name))
      report(kind::kMissingInput, instance.loc, instance_id, name,
             "subgraph instance '" + instance_id + "' must set parameter '" + name + "' (" + def.file +
                 " declares it without a default)");
  for (const auto& [port, binding] : instance.inputs)
    if (std::find(input_names.begin(), input_names.end(), port) == input_names.end())
      report(kind::kUnknownPort, binding.key_loc, instance_id, port,
             suggested("subgraph " + def.file + " has no input '" + port + "' (inputs: " + listed(input_names) + ")",
                       port, input_names));
  for (const auto& name : input_names)
    if (!instance.inputs.count(name))
      report(kind::kMissingInput, instance.loc, instance_id, name,
             "input '" + name + "' of subgraph instance '" + instance_id + "' (" + def.file + ") is not connected");

  std::set<std::string> inner;
  for (const NodeDecl& n : def.nodes) inner.insert(n.id);
  const std::string prefix = instance_id + "/";
  for (const NodeDecl& written : def.nodes) {
    NodeDecl node = written;
    node.id = prefix + written.id;
    for (const auto& [key, setting] : written.params) {
      if (!refers(setting.value)) continue;
      std::optional<ParamSetting> value;
      if (setting.value.IsScalar()) {
        value = substituted(setting, key, def, instance_id, instance, node.id, report);
      } else if (std::optional<YAML::Node> built = substituted_collection(setting, setting.value, key, def, instance_id,
                                                                           instance, node.id, report)) {
        value = ParamSetting{*built, setting.loc, setting.key_loc, setting.base_dir};
      }
      node.params.erase(key);
      if (value) node.params.emplace(key, std::move(*value));
    }
    for (auto& [port, binding] : node.inputs) {
      std::vector<InputSource> sources;
      for (const InputSource& source : binding.sources) {
        if (source.from_node == "input") {
          const auto given = instance.inputs.find(source.from_port);
          if (std::find(input_names.begin(), input_names.end(), source.from_port) == input_names.end()) {
            report(kind::kDanglingReference, source.loc, node.id, port,
                   suggested("'input." + source.from_port + "' names no input of subgraph " + def.file + " (inputs: " +
                                 listed(input_names) + ")",
                             source.from_port, input_names));
          } else if (source.from_element) {
            report(kind::kBadStructure, source.loc, node.id, port,
                   "a subgraph input is one connection: write 'input." + source.from_port + "' without an element");
          } else if (given != instance.inputs.end()) {
            sources.insert(sources.end(), given->second.sources.begin(), given->second.sources.end());
            if (given->second.listed) binding.listed = true;
          }
        } else if (inner.count(source.from_node)) {
          InputSource local = source;
          local.from_node = prefix + source.from_node;
          sources.push_back(std::move(local));
        } else {
          report(kind::kDanglingReference, source.loc, node.id, port,
                 "node '" + written.id + "' of subgraph " + def.file + " reads '" + source.from_node + "." +
                     source.from_port + "': a subgraph reads only its inputs ('input.<name>', declared: " +
                     listed(input_names) + ") and its own nodes");
        }
      }
      binding.sources = std::move(sources);
      if (binding.sources.size() > 1) binding.listed = true;
      sync_front(binding);
    }
    // An input left without a source (reported above) is dropped, so that validate does not
    // report it a second time as dangling.
    std::erase_if(node.inputs, [](const auto& entry) { return entry.second.sources.empty(); });
    out.push_back(std::move(node));
  }
  for (const auto& [name, source] : def.outputs) {
    InputSource inner_port = source;
    inner_port.from_node = prefix + source.from_node;
    outputs.emplace(instance_id + "." + name, std::move(inner_port));
  }
}

void resolve_subgraph_outputs(std::vector<NodeDecl>& nodes, const std::map<std::string, InputSource>& outputs,
                              const std::map<std::string, std::string>& instances, const Report& report) {
  for (NodeDecl& node : nodes) {
    for (auto& [port, binding] : node.inputs) {
      for (InputSource& source : binding.sources) {
        const auto instance = instances.find(source.from_node);
        if (instance == instances.end()) continue;
        const auto output = outputs.find(source.from_node + "." + source.from_port);
        if (output == outputs.end() || source.from_element) {
          std::vector<std::string> names;
          for (const auto& [key, value] : outputs)
            if (key.rfind(source.from_node + ".", 0) == 0) names.push_back(key.substr(source.from_node.size() + 1));
          report(kind::kUnknownPort, source.loc, node.id, port,
                 output == outputs.end()
                     ? suggested("subgraph instance '" + source.from_node + "' (" + instance->second +
                                     ") has no output '" + source.from_port + "' (outputs: " + listed(names) + ")",
                                 source.from_port, names)
                     : "subgraph output '" + source.from_node + "." + source.from_port + "' is one port, not an array");
          continue;
        }
        const SourceLoc loc = source.loc;
        source = output->second;
        source.loc = loc;
      }
      sync_front(binding);
    }
  }
}

}  // namespace visionpipe::core::internal
