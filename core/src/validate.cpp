// Checking a parsed pipeline against the registered stages' contracts, and ordering it.
//
// Every node is checked completely (stage, each parameter, each input) and every problem is
// reported, so that one `visionpipe validate` lists all that must be fixed.
#include "visionpipe/core/validate.hpp"

#include <glob.h>

#include <algorithm>
#include <deque>
#include <exception>
#include <map>
#include <set>
#include <system_error>
#include <utility>

#include "stage_failure.hpp"

namespace visionpipe::core {

namespace fs = std::filesystem;

namespace {

const PortSpec* find_port(const std::vector<PortSpec>& ports, const std::string& name) {
  for (const auto& p : ports)
    if (p.name == name) return &p;
  return nullptr;
}

bool is_glob(const std::string& path) { return path.find_first_of("*?[") != std::string::npos; }

// What is wrong with an input path at validate time, or "" when it exists (a glob: matches).
std::string missing_input(const std::string& path) {
  if (path.empty()) return {};
  if (is_glob(path)) {
    glob_t matches{};
    const int rc = ::glob(path.c_str(), GLOB_NOSORT, nullptr, &matches);
    ::globfree(&matches);
    if (rc == GLOB_NOMATCH) return "no file matches '" + path + "'";
    if (rc != 0) return "cannot expand '" + path + "': a folder on the way could not be read";
    return {};
  }
  std::error_code ec;
  if (!fs::exists(path, ec)) return "'" + path + "' does not exist";
  return {};
}

const ParamSpec* find_param(const std::vector<ParamSpec>& params, const std::string& name) {
  for (const auto& p : params)
    if (p.name == name) return &p;
  return nullptr;
}

Diagnostic error_diagnostic(const char* kind, SourceLoc loc, std::string node_id, std::string key,
                            std::string message) {
  Diagnostic d;
  d.kind = kind;
  d.loc = std::move(loc);
  d.node_id = std::move(node_id);
  d.key = std::move(key);
  d.message = std::move(message);
  return d;
}

// The parameter that `old_name` is a deprecated name of, or nullptr.
const ParamSpec* find_param_by_alias(const std::vector<ParamSpec>& params, const std::string& old_name) {
  for (const auto& p : params)
    if (std::find(p.deprecated_aliases.begin(), p.deprecated_aliases.end(), old_name) != p.deprecated_aliases.end())
      return &p;
  return nullptr;
}

std::string deprecation_message(const std::string& what, const std::string& old_name, const std::string& new_name) {
  return what + " '" + old_name + "' is deprecated: use '" + new_name + "' (the old name goes in the next release)";
}

class Validator {
 public:
  Validator(const ParseResult& parsed, const Registry& registry, const ValidateOptions& options)
      : doc_(parsed.doc), registry_(registry) {
    std::error_code ec;
    fs::path output_dir = fs::absolute(options.output_dir, ec);
    output_dir_ = (ec ? options.output_dir : output_dir).lexically_normal();
    pipeline_dir_ = doc_.file.parent_path();
    check_input_files_ = options.check_input_files;
    diagnostics_ = parsed.diagnostics;
    parse_failed_ = has_errors(parsed.diagnostics);
  }

  ValidationResult run() {
    for (const auto& error : registry_.errors())
      add(kind::kPluginLoad, {error.file.string(), 0, 0}, "", "", error.message);

    index_nodes();
    stages_.assign(nodes_.size(), nullptr);
    params_.assign(nodes_.size(), ParamValues{});
    edges_.assign(nodes_.size(), {});
    policies_.assign(nodes_.size(), {});
    output_types_.assign(nodes_.size(), {});
    sources_.assign(nodes_.size(), {});
    // An entry that could not be read leaves the tree incomplete: its frames are not looked for.
    const bool frames_unread = std::any_of(diagnostics_.begin(), diagnostics_.end(), [](const Diagnostic& d) {
      return d.kind == kind::kFrames && d.severity == Severity::kError;
    });
    std::optional<FrameTree> tree = validate_frames(doc_.frames, diagnostics_);
    if (frames_unread) tree.reset();
    contracts_.assign(nodes_.size(), Contract{});
    for (size_t i = 0; i < nodes_.size(); ++i) {
      check_node(i);
      if (tree && stages_[i]) check_frame_params(*nodes_[i], *stages_[i], params_[i], *tree, diagnostics_);
    }
    // After every node's parameters: a port typed by a parameter is known on both ends.
    for (size_t i = 0; i < nodes_.size(); ++i) check_inputs(i, stages_[i]);
    check_profiles();
    check_has_source();
    check_timing();
    const std::vector<size_t> order = topological_order();

    ValidationResult result;
    result.diagnostics = std::move(diagnostics_);
    if (!has_errors(result.diagnostics)) result.pipeline = build(order);
    return result;
  }

 private:
  void add(const char* kind, SourceLoc loc, std::string node_id, std::string key, std::string message) {
    diagnostics_.push_back(
        error_diagnostic(kind, std::move(loc), std::move(node_id), std::move(key), std::move(message)));
  }

  void warn(const char* kind, SourceLoc loc, std::string node_id, std::string key, std::string message) {
    add(kind, std::move(loc), std::move(node_id), std::move(key), std::move(message));
    diagnostics_.back().severity = Severity::kWarning;
  }

  // The parser keeps ids unique; a document built by other means is checked all the same.
  void index_nodes() {
    for (const auto& node : doc_.nodes) {
      if (auto it = index_.find(node.id); it != index_.end()) {
        add(kind::kDuplicateId, node.loc, node.id, "id",
            "node id '" + node.id + "' is used twice: at " + nodes_[it->second]->loc.str() + " and at " +
                node.loc.str());
        continue;
      }
      index_.emplace(node.id, nodes_.size());
      nodes_.push_back(&node);
      ids_.push_back(node.id);
    }
  }

  void check_node(size_t i) {
    const NodeDecl& node = *nodes_[i];
    const StageEntry* entry = node.stage.empty() ? nullptr : registry_.find_stage(node.stage);
    // An empty stage was already reported by the parser.
    if (!entry && !node.stage.empty()) {
      add(kind::kUnknownStage, node.stage_loc.line ? node.stage_loc : node.loc, node.id, "stage",
          with_suggestion("unknown stage '" + node.stage + "'", nearest_name(node.stage, registry_.stage_names())));
    }
    if (entry && entry->info.name != node.stage)
      warn(kind::kDeprecated, node.stage_loc.line ? node.stage_loc : node.loc, node.id, "stage",
           deprecation_message("stage", node.stage, entry->info.name));
    stages_[i] = entry;
    if (entry) {
      check_params(i, *entry);
      check_port_types(i, *entry);
    }
  }

  // The node's contract, each port typed by a parameter (PortSpec::type_param) typed by its value,
  // which must name a known packet type.
  void check_port_types(size_t i, const StageEntry& entry) {
    const NodeDecl& node = *nodes_[i];
    contracts_[i] = node_contract(entry.info.contract, params_[i]);
    std::set<std::string> reported;
    for (const auto* ports : {&entry.info.contract.inputs, &entry.info.contract.outputs})
      for (const PortSpec& port : *ports) {
        if (port.type_param.empty() || !params_[i].has(port.type_param) || reported.count(port.type_param)) continue;
        const std::string& type = std::get<std::string>(params_[i].at(port.type_param));
        if (type != kAnyPacketType && registry_.packet_type(type)) continue;
        reported.insert(port.type_param);
        // Reported once here; its connections are not checked against a type that does not exist.
        for (auto* resolved : {&contracts_[i].inputs, &contracts_[i].outputs})
          for (PortSpec& p : *resolved)
            if (p.type_param == port.type_param) p.type = std::string(kAnyPacketType);
        std::vector<std::string> types;
        for (const PacketTypeInfo& t : registry_.packet_types())
          if (t.name != kAnyPacketType) types.push_back(t.name);
        const auto setting = node.params.find(port.type_param);
        const SourceLoc loc = setting != node.params.end() ? setting->second.loc : node.loc;
        add(kind::kOutOfRange, loc, node.id, port.type_param,
            with_suggestion("parameter '" + port.type_param + "' (the packet type of port '" + port.name + "') is '" +
                                type + "', which is not a packet type (types: " + join_names(types) + ")",
                            nearest_name(type, types)));
      }
  }

  void check_params(size_t i, const StageEntry& entry) {
    NodeParamsResult checked = validate_node_params(*nodes_[i], entry, pipeline_dir_, output_dir_, check_input_files_);
    for (Diagnostic& d : checked.diagnostics) diagnostics_.push_back(std::move(d));
    params_[i] = std::move(checked.values);
  }


  void check_inputs(size_t i, const StageEntry* entry) {
    const NodeDecl& node = *nodes_[i];
    for (const auto& [port, binding] : node.inputs) {
      const PortSpec* input = nullptr;
      if (entry) {
        const auto& inputs = contracts_[i].inputs;
        input = find_port(inputs, port);
        if (!input) {
          add(kind::kUnknownPort, binding.key_loc.line ? binding.key_loc : binding.loc, node.id, port,
              with_suggestion("stage " + node.stage + " has no input '" + port + "' (inputs: " +
                                  join_names(port_names(inputs)) + ")",
                              nearest_name(port, port_names(inputs))));
        }
      }
      if (input) check_matching(i, port, binding, *input);
      for (const InputSource& source : binding.sources) {
        const std::string* output_type = check_source(i, port, source, input);
        if (output_type) output_types_[i][port] = *output_type;
      }
    }
    if (!entry) return;
    for (const auto& input : contracts_[i].inputs) {
      if (!input.required || node.inputs.count(input.name)) continue;
      add(kind::kMissingInput, node.loc, node.id, input.name,
          "required input '" + input.name + "' (" + input.type + ") of stage " + node.stage +
              " is not connected; write inputs: {" + input.name + ": <node>.<port>}");
    }
    if (!node.inputs.empty()) {
      bool triggered = false;
      for (const auto& [port, binding] : node.inputs)
        if (auto it = policies_[i].find(port); it != policies_[i].end() && it->second.policy.triggers()) triggered = true;
      if (!triggered && !policies_[i].empty())
        add(kind::kBadPolicy, node.loc, node.id, "inputs",
            "no connected input of node '" + node.id + "' triggers calls: every one is matched by a policy "
            "other than exact, so the stage would never be called; connect an exact input or make one exact");
    }
  }

  // --- runtime profiles ----------------------------------------------------------------------

  void check_profiles() {
    const ProfilesDecl& decl = doc_.profiles;
    if (!decl.present) return;
    std::vector<std::string> names;
    for (const ProfileDecl& p : decl.profiles) names.push_back(p.name);
    ResolvedProfiles out;
    out.names = names;
    bool ok = true;
    // A profile name written in default, above or below: its index.
    const auto profile_index = [&](const std::string& name, const SourceLoc& loc, const char* field) -> size_t {
      const auto it = std::find(names.begin(), names.end(), name);
      if (it != names.end()) return static_cast<size_t>(it - names.begin());
      add(kind::kProfile, loc, "", field,
          with_suggestion("profiles: " + std::string(field) + " names profile '" + name + "', which is not declared (profiles: " +
                              join_names(names) + ")",
                          nearest_name(name, names)));
      ok = false;
      return 0;
    };
    if (names.empty()) {
      add(kind::kProfile, decl.loc, "", "profiles", "'profiles' declares no profile (each is name: {node.param: value})");
      return;
    }
    if (decl.default_profile.empty()) {
      add(kind::kProfile, decl.loc, "", "default",
          "profiles: 'default' is missing: the profile in effect from the first frame (one of " + join_names(names) + ")");
      ok = false;
    } else {
      out.default_profile = profile_index(decl.default_profile, decl.default_loc, "default");
    }
    // Every profile's settings, node by node, validated as the node's own parameters are.
    std::map<size_t, std::vector<std::vector<const ProfileSetting*>>> by_node;  // node -> per profile
    for (size_t p = 0; p < decl.profiles.size(); ++p)
      for (const ProfileSetting& setting : decl.profiles[p].settings)
        if (const auto node = check_profile_setting(decl.profiles[p].name, setting)) {
          auto& per_profile = by_node[*node];
          per_profile.resize(decl.profiles.size());
          per_profile[p].push_back(&setting);
        } else {
          ok = false;
        }
    out.values.assign(names.size(), {});
    for (const auto& [node, per_profile] : by_node) {
      out.nodes.push_back(node);
      for (size_t p = 0; p < names.size(); ++p) {
        std::optional<ParamValues> values = profile_values(node, names[p], per_profile[p]);
        if (!values) ok = false;
        out.values[p].push_back(values ? std::move(*values) : ParamValues{});
      }
    }
    if (decl.selector && !check_selector(*decl.selector, out, profile_index)) ok = false;
    if (!ok) return;
    // The reconfigured nodes come after the selector's (the executor orders their steps so).
    if (out.selector_node)
      for (size_t node : out.nodes) edges_[*out.selector_node].push_back(node);
    profiles_ = std::move(out);
  }

  // One `node.param` of a profile: the node exists, its stage declares the parameter, and the
  // parameter is reconfigurable. The node's index, or nullopt (reported).
  std::optional<size_t> check_profile_setting(const std::string& profile, const ProfileSetting& s) {
    const std::string written = s.node + "." + s.param;
    const SourceLoc& at = s.setting.key_loc;
    const auto node = index_.find(s.node);
    if (node == index_.end()) {
      std::string hint;
      for (const std::string& id : ids_)
        if (id.rfind(s.node + "/", 0) == 0) {
          hint = " ('" + s.node + "' is a subgraph instance: name one of its nodes, e.g. " + id + "." + s.param + ")";
          break;
        }
      add(kind::kDanglingReference, at, s.node, s.param,
          with_suggestion("profile '" + profile + "': '" + written + "' names node '" + s.node +
                              "', which the pipeline does not have" + hint,
                          hint.empty() && diagnostics_.size() < kMaxListedDiagnostics ? nearest_name(s.node, ids_)
                                                                                       : std::string()));
      return std::nullopt;
    }
    const StageEntry* entry = stages_[node->second];
    if (!entry) return std::nullopt;  // its unknown stage is reported at the node
    const auto& params = entry->info.contract.params;
    const ParamSpec* spec = find_param(params, s.param);
    std::vector<std::string> reconfigurable;
    for (const auto& p : params)
      if (p.reconfigurable) reconfigurable.push_back(p.name);
    if (!spec) {
      add(kind::kUnknownKey, at, s.node, s.param,
          with_suggestion("profile '" + profile + "': stage " + entry->info.name + " (node '" + s.node +
                              "') has no parameter '" + s.param + "' (reconfigurable: " + join_names(reconfigurable) + ")",
                          nearest_name(s.param, port_names_of(params))));
      return std::nullopt;
    }
    if (entry->info.contract.is_source()) {
      add(kind::kProfile, at, s.node, s.param,
          "profile '" + profile + "': node '" + s.node + "' is a source (" + entry->info.name + "): profiles set "
          "stages with inputs, which wait for the selector's reading");
      return std::nullopt;
    }
    if (!spec->reconfigurable) {
      add(kind::kProfile, at, s.node, s.param,
          "profile '" + profile + "': parameter '" + s.param + "' of stage " + entry->info.name +
              " is not reconfigurable: it is fixed when the run starts (reconfigurable: " + join_names(reconfigurable) + ")");
      return std::nullopt;
    }
    return node->second;
  }

  static std::vector<std::string> port_names_of(const std::vector<ParamSpec>& params) {
    std::vector<std::string> names;
    for (const auto& p : params) names.push_back(p.name);
    return names;
  }

  // The node's complete parameters in one profile: its own, the profile's settings over them,
  // checked like its own (values, files, cross checks). Only what the profile's settings cause
  // is reported (the node's own problems were, once); nullopt on an error.
  std::optional<ParamValues> profile_values(size_t node, const std::string& profile,
                                            const std::vector<const ProfileSetting*>& settings) {
    if (settings.empty()) return params_[node];
    NodeDecl merged = *nodes_[node];
    std::vector<SourceLoc> locs;
    for (const ProfileSetting* s : settings) {
      merged.params.erase(s->param);
      merged.params.emplace(s->param, s->setting);
      locs.push_back(s->setting.loc);
      locs.push_back(s->setting.key_loc);
    }
    NodeParamsResult checked = validate_node_params(merged, *stages_[node], pipeline_dir_, output_dir_, check_input_files_);
    bool failed = false;
    for (Diagnostic& d : checked.diagnostics) {
      const bool at_profile = std::find(locs.begin(), locs.end(), d.loc) != locs.end();
      if (!at_profile && d.severity == Severity::kWarning) continue;
      if (!at_profile && d.loc != merged.loc) continue;  // one of the node's own settings: reported already
      if (d.severity == Severity::kError) failed = true;
      d.message = "profile '" + profile + "': " + d.message;
      diagnostics_.push_back(std::move(d));
    }
    if (failed) return std::nullopt;
    return std::move(checked.values);
  }

  // The selector's output exists and is a scalar; its node does not depend on a node the profiles
  // reconfigure (a reading cannot wait for a frame it decides); above and below are profiles.
  template <class ProfileIndex>
  bool check_selector(const ProfileSelector& sel, ResolvedProfiles& out, const ProfileIndex& profile_index) {
    bool ok = true;
    out.above = profile_index(sel.above, sel.above_loc, "above");
    out.below = profile_index(sel.below, sel.below_loc, "below");
    out.threshold = *sel.threshold;
    out.hysteresis = sel.hysteresis;
    const InputSource& from = sel.from;
    const auto producer = index_.find(from.from_node);
    if (producer == index_.end()) {
      add(kind::kDanglingReference, from.loc, "", "from",
          with_suggestion("select: 'from' names node '" + from.from_node + "', which does not exist",
                          nearest_name(from.from_node, ids_)));
      return false;
    }
    const StageEntry* entry = stages_[producer->second];
    if (!entry) return false;
    const auto& outputs = contracts_[producer->second].outputs;
    const PortSpec* output = find_port(outputs, from.from_port);
    const std::string written = from.from_node + "." + from.from_port;
    if (!output) {
      add(kind::kUnknownPort, from.loc, "", "from",
          with_suggestion("select: node '" + from.from_node + "' (" + entry->info.name + ") has no output '" +
                              from.from_port + "' (outputs: " + join_names(port_names(outputs)) + ")",
                          nearest_name(from.from_port, port_names(outputs))));
      return false;
    }
    if (output->array != from.from_element.has_value()) {
      add(kind::kUnknownPort, from.loc, "", "from",
          "select: output '" + written + "' is " + (output->array ? "an array: name one element, e.g. '" + written + ".0'"
                                                                   : std::string("not an array")));
      return false;
    }
    if (output->type != PacketTraits<Scalar>::kName) {
      add(kind::kTypeMismatch, from.loc, "", "from",
          "select: the selector compares a reading with its threshold: it needs a '" +
              std::string(PacketTraits<Scalar>::kName) + "' output, but " + written + " produces '" + output->type + "'");
      return false;
    }
    // Ordering: every reconfigured node waits for the selector's node (see the executor).
    for (size_t node : out.nodes) {
      if (node == producer->second || reaches(node, producer->second)) {
        add(kind::kProfile, from.loc, "", "from",
            "select: '" + written + "' depends on node '" + ids_[node] + "', which the profiles reconfigure: the "
            "reading of a frame decides the profile of the frames after it, so the selector must not wait for "
            "a node it reconfigures (read the reading from upstream of it)");
        ok = false;
      }
    }
    out.selector_node = producer->second;
    out.selector_port = from.from_port;
    out.selector_element = from.from_element;
    return ok;
  }

  // Whether `to` depends on `from` through inputs.
  bool reaches(size_t from, size_t to) const {
    std::vector<bool> seen(nodes_.size(), false);
    std::vector<size_t> stack{from};
    while (!stack.empty()) {
      const size_t u = stack.back();
      stack.pop_back();
      if (u == to) return true;
      for (size_t v : edges_[u])
        if (!seen[v]) {
          seen[v] = true;
          stack.push_back(v);
        }
    }
    return false;
  }

  // `image3` for an array output `image` that replaced numbered ports: that output, and `source`
  // rewritten to element 3. Null otherwise.
  static const PortSpec* numbered_alias(const std::vector<PortSpec>& outputs, InputSource& source) {
    const std::string& name = source.from_port;
    const size_t digits = name.find_last_not_of("0123456789") + 1;
    const std::optional<size_t> element = parse_element_index(std::string_view(name).substr(digits));
    if (digits == 0 || !element) return nullptr;
    const PortSpec* output = find_port(outputs, name.substr(0, digits));
    if (!output || !output->array || !output->numbered_aliases) return nullptr;
    source.from_element = element;
    source.from_port = output->name;
    return output;
  }

  // The producer of one connection: exists, has the port, of a compatible type. Its type, or null.
  const std::string* check_source(size_t i, const std::string& port, const InputSource& source, const PortSpec* input) {
    const NodeDecl& node = *nodes_[i];
    auto producer = index_.find(source.from_node);
    if (producer == index_.end()) {
      // Every id is a candidate: past the listed diagnostics the search is not worth its time.
      const bool suggest = diagnostics_.size() < kMaxListedDiagnostics;
      add(kind::kDanglingReference, source.loc, node.id, port,
          with_suggestion("input '" + port + "' names node '" + source.from_node + "', which does not exist",
                          suggest ? nearest_name(source.from_node, ids_) : std::string()));
      return nullptr;
    }
    edges_[producer->second].push_back(i);
    const NodeDecl& from = *nodes_[producer->second];
    const StageEntry* from_entry = stages_[producer->second];
    if (!from_entry) return nullptr;  // its unknown stage is reported at the producer
    const auto& outputs = contracts_[producer->second].outputs;
    InputSource resolved = source;
    const PortSpec* output = find_port(outputs, source.from_port);
    if (!output && !source.from_element) output = numbered_alias(outputs, resolved);
    if (!output) {
      add(kind::kUnknownPort, source.loc, node.id, port,
          with_suggestion("node '" + from.id + "' (" + from.stage + ") has no output '" + source.from_port +
                              "' (outputs: " + join_names(port_names(outputs)) + ")",
                          nearest_name(source.from_port, port_names(outputs))));
      return nullptr;
    }
    const std::string written = from.id + "." + source.from_port;
    if (resolved.from_element && !source.from_element) {
      warn(kind::kDeprecated, source.loc, node.id, port,
           deprecation_message("output", written, from.id + "." + resolved.from_port + "." +
                                                      std::to_string(*resolved.from_element)));
    } else if (output->array && !source.from_element) {
      add(kind::kUnknownPort, source.loc, node.id, port,
          "output '" + written + "' is an array (its size is known when the run starts): connect one "
          "element, e.g. '" + written + ".0'");
      return nullptr;
    } else if (!output->array && source.from_element) {
      add(kind::kUnknownPort, source.loc, node.id, port,
          "output '" + written + "' is not an array: write '" + written + "' without ." +
              std::to_string(*source.from_element));
      return nullptr;
    }
    sources_[i][port].push_back(std::move(resolved));
    // "any" on either side cannot be checked before the run.
    if (input && input->type != output->type && input->type != kAnyPacketType && output->type != kAnyPacketType) {
      add(kind::kTypeMismatch, source.loc, node.id, port,
          "input '" + port + "' takes '" + input->type + "', but " + from.id + "." + source.from_port +
              " produces '" + output->type + "'");
      return nullptr;
    }
    return &output->type;
  }

  // The input's policy: the contract's, or what the pipeline writes over it; arrays and queues.
  void check_matching(size_t i, const std::string& port, const InputBinding& binding, const PortSpec& input) {
    const NodeDecl& node = *nodes_[i];
    if (binding.listed && !input.array)
      add(kind::kBadPolicy, binding.loc, node.id, port,
          "input '" + port + "' takes one connection, not a list (only array inputs take several)");
    Matching m{input.policy, input.queue_capacity > 0 ? input.queue_capacity : kDefaultInputQueueCapacity, binding.key_loc};
    bool ok = true;
    if (!binding.policy.empty()) {
      const auto parsed = input_policy_kind(binding.policy);
      if (!parsed) {
        add(kind::kBadPolicy, binding.policy_loc, node.id, port,
            with_suggestion("input '" + port + "': unknown policy '" + binding.policy +
                                "' (policies: exact, nearest, interpolate, between, latest, once)",
                            nearest_name(binding.policy, {"exact", "nearest", "interpolate", "between", "latest", "once"})));
        ok = false;
      } else {
        if (*parsed != input.policy.kind) m.policy = InputPolicy{*parsed, 0};
        m.loc = binding.policy_loc;
      }
    }
    if (binding.tolerance_ms) {
      if (!m.policy.has_tolerance()) {
        add(kind::kBadPolicy, binding.tolerance_loc, node.id, port,
            "input '" + port + "': tolerance_ms applies to the nearest and interpolate policies, not to '" +
                std::string(to_string(m.policy.kind)) + "'");
        ok = false;
      } else if (!(*binding.tolerance_ms > 0) || *binding.tolerance_ms > 1e9) {
        add(kind::kBadPolicy, binding.tolerance_loc, node.id, port,
            "input '" + port + "': tolerance_ms must be above 0 (and at most 1e9), got " +
                readable_number(*binding.tolerance_ms));
        ok = false;
      } else {
        m.policy.tolerance_ns = static_cast<std::int64_t>(std::llround(*binding.tolerance_ms * 1e6));
      }
    }
    if (ok && m.policy.has_tolerance() && m.policy.tolerance_ns <= 0)
      add(kind::kBadPolicy, binding.policy_loc.line ? binding.policy_loc : binding.key_loc, node.id, port,
          "input '" + port + "': policy '" + std::string(to_string(m.policy.kind)) +
              "' needs a tolerance: write tolerance_ms: <milliseconds>");
    if (binding.queue) {
      if (*binding.queue < 1 || *binding.queue > 1000000) {
        add(kind::kBadPolicy, binding.queue_loc, node.id, port,
            "input '" + port + "': queue must be 1 to 1000000 packets, got " + std::to_string(*binding.queue));
      } else {
        m.queue_capacity = static_cast<size_t>(*binding.queue);
      }
    }
    if (m.policy.kind == InputPolicy::Kind::kBetween && input.array)
      add(kind::kBadPolicy, m.loc, node.id, port, "input '" + port + "': an array input cannot batch (policy between)");
    policies_[i][port] = m;
  }

  // After every node: timed and lockstep sources do not mix; policies that need timestamps need a
  // timed pipeline; interpolation needs a type that can be blended.
  void check_timing() {
    std::vector<size_t> timed, lockstep;
    for (size_t i = 0; i < nodes_.size(); ++i) {
      if (!stages_[i] || !stages_[i]->info.contract.is_source()) continue;
      (stages_[i]->info.contract.timed ? timed : lockstep).push_back(i);
    }
    timed_ = !timed.empty() && lockstep.empty();
    if (!timed.empty() && !lockstep.empty()) {
      const NodeDecl& a = *nodes_[timed.front()];
      const NodeDecl& b = *nodes_[lockstep.front()];
      add(kind::kMixedTiming, b.stage_loc.line ? b.stage_loc : b.loc, b.id, "stage",
          "source '" + b.id + "' (" + b.stage + ") has no timestamps of its own, but source '" + a.id + "' (" +
              a.stage + ", " + a.stage_loc.str() + ") is timed: a pipeline replays either every source by its "
              "timestamps or every source frame by frame");
    }
    for (size_t i = 0; i < nodes_.size(); ++i) {
      for (const auto& [port, m] : policies_[i]) {
        if (m.policy.has_tolerance() && timed.empty())
          add(kind::kBadPolicy, m.loc, nodes_[i]->id, port,
              "input '" + port + "': policy '" + std::string(to_string(m.policy.kind)) +
                  "' matches by timestamp, but no source of this pipeline is timed (frame-by-frame pipelines match "
                  "by frame: use exact, latest, between or once)");
        if (m.policy.kind == InputPolicy::Kind::kInterpolate) {
          auto type = output_types_[i].find(port);
          if (type == output_types_[i].end()) continue;
          const PacketTypeInfo* info = registry_.packet_type(type->second);
          if (!info || !info->interpolate)
            add(kind::kBadPolicy, m.loc, nodes_[i]->id, port,
                "input '" + port + "': policy 'interpolate' needs a packet type that can be blended; '" + type->second +
                    "' cannot (use nearest)");
        }
      }
    }
  }

  void check_has_source() {
    for (const auto* node : nodes_)
      if (node->inputs.empty()) return;
    // A file that did not parse has no nodes; that was reported already.
    if (nodes_.empty() && parse_failed_) return;
    SourceLoc loc{doc_.file.string(), 0, 0};
    if (!nodes_.empty()) loc = {nodes_.front()->loc.file, 0, 0};
    add(kind::kNoSource, loc, "", "",
        nodes_.empty() ? "the pipeline has no nodes"
                       : "no node is a source (every node has inputs), so no frame could ever start");
  }

  // Kahn's algorithm; among ready nodes the earliest in the file goes first, so the order is
  // stable. Nodes left over sit on or behind a cycle; each cycle is reported once.
  std::vector<size_t> topological_order() {
    const size_t n = nodes_.size();
    std::vector<size_t> in_degree(n, 0);
    for (size_t u = 0; u < n; ++u)
      for (size_t v : edges_[u]) ++in_degree[v];
    std::set<size_t> ready;
    for (size_t u = 0; u < n; ++u)
      if (in_degree[u] == 0) ready.insert(u);
    std::vector<size_t> order;
    while (!ready.empty()) {
      const size_t u = *ready.begin();
      ready.erase(ready.begin());
      order.push_back(u);
      for (size_t v : edges_[u])
        if (--in_degree[v] == 0) ready.insert(v);
    }
    if (order.size() < n) report_cycles(in_degree);
    return order;
  }

  // Tarjan's strongly connected components (iterative: a long chain must not exhaust the stack),
  // linear in nodes and edges. Each component that holds a cycle is reported once, through its
  // earliest node in the file.
  void report_cycles(const std::vector<size_t>& in_degree) {
    const size_t n = nodes_.size();
    constexpr size_t kUnvisited = static_cast<size_t>(-1);
    std::vector<size_t> visit_index(n, kUnvisited), low(n, 0);
    std::vector<size_t> component(n, kUnvisited);
    std::vector<bool> on_stack(n, false);
    std::vector<size_t> stack;
    std::vector<std::pair<size_t, size_t>> call;  // (node, next edge to follow)
    size_t counter = 0, components = 0;
    std::vector<size_t> earliest;  // per component, its earliest node
    std::vector<bool> has_cycle;
    for (size_t root = 0; root < n; ++root) {
      if (in_degree[root] == 0 || visit_index[root] != kUnvisited) continue;
      call.push_back({root, 0});
      visit_index[root] = low[root] = counter++;
      stack.push_back(root);
      on_stack[root] = true;
      while (!call.empty()) {
        auto& [u, next] = call.back();
        if (next < edges_[u].size()) {
          const size_t v = edges_[u][next++];
          if (visit_index[v] == kUnvisited) {
            visit_index[v] = low[v] = counter++;
            stack.push_back(v);
            on_stack[v] = true;
            call.push_back({v, 0});
          } else if (on_stack[v]) {
            low[u] = std::min(low[u], visit_index[v]);
          }
          continue;
        }
        const size_t done = u;
        call.pop_back();
        if (!call.empty()) low[call.back().first] = std::min(low[call.back().first], low[done]);
        if (low[done] != visit_index[done]) continue;
        size_t first = done, size = 0;
        for (size_t w = kUnvisited; w != done;) {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = false;
          component[w] = components;
          first = std::min(first, w);
          ++size;
        }
        bool self_loop = false;
        for (size_t v : edges_[done]) self_loop |= v == done;
        earliest.push_back(first);
        has_cycle.push_back(size > 1 || self_loop);
        ++components;
      }
    }
    std::vector<size_t> starts;
    for (size_t c = 0; c < components; ++c)
      if (has_cycle[c]) starts.push_back(earliest[c]);
    std::sort(starts.begin(), starts.end());
    std::vector<size_t> parent(n, n);  // reset after each search, so one array serves all
    for (size_t start : starts) report_cycle_through(start, component, parent);
  }

  // Shortest cycle through `start` inside its strongly connected component.
  void report_cycle_through(size_t start, const std::vector<size_t>& component, std::vector<size_t>& parent) {
    const size_t n = nodes_.size();
    std::vector<size_t> touched;
    std::deque<size_t> queue{start};
    size_t last = n;  // the node whose edge closes the cycle back to start
    while (!queue.empty() && last == n) {
      const size_t u = queue.front();
      queue.pop_front();
      for (size_t v : edges_[u]) {
        if (v == start) {
          last = u;
          break;
        }
        if (component[v] == component[start] && parent[v] == n) {
          parent[v] = u;
          touched.push_back(v);
          queue.push_back(v);
        }
      }
    }
    std::vector<size_t> path;
    for (size_t u = last; u != start && u != n; u = parent[u]) path.push_back(u);
    path.push_back(start);
    std::reverse(path.begin(), path.end());
    std::string text;
    for (size_t u : path) text += nodes_[u]->id + " -> ";
    text += nodes_[start]->id;

    const NodeDecl& node = *nodes_[start];
    std::string port;
    SourceLoc loc = node.loc;
    for (const auto& [name, binding] : node.inputs)
      for (const InputSource& source : binding.sources)
        if (port.empty() && source.from_node == nodes_[last]->id) {
          port = name;
          loc = source.loc;
        }
    add(kind::kCycle, loc, node.id, port,
        "the inputs form a cycle: " + text + " (each feeds the next); a node cannot depend on its own output");
    for (size_t v : touched) parent[v] = n;
  }

  ValidatedPipeline build(const std::vector<size_t>& order) const {
    ValidatedPipeline out;
    out.name = doc_.name;
    out.description = doc_.description;
    out.file = doc_.file;
    out.timed = timed_;
    for (const FrameEntry& e : doc_.frames) out.frames.push_back(e.decl);
    std::vector<size_t> position(nodes_.size(), 0);
    for (size_t k = 0; k < order.size(); ++k) position[order[k]] = k;
    if (profiles_) {
      ResolvedProfiles profiles = *profiles_;
      for (size_t& node : profiles.nodes) node = position[node];
      if (profiles.selector_node) profiles.selector_node = position[*profiles.selector_node];
      out.profiles = std::move(profiles);
    }
    for (size_t i : order) {
      const NodeDecl& node = *nodes_[i];
      ResolvedNode resolved;
      resolved.id = node.id;
      resolved.stage = stages_[i];
      resolved.params = params_[i];
      // A node the profiles set starts with the default profile's values.
      if (profiles_)
        for (size_t k = 0; k < profiles_->nodes.size(); ++k)
          if (profiles_->nodes[k] == i) resolved.params = profiles_->values[profiles_->default_profile][k];
      resolved.loc = node.loc;
      for (const auto& [port, binding] : node.inputs) {
        const Matching& m = policies_[i].at(port);
        for (const InputSource& source : sources_[i].at(port))
          resolved.inputs.push_back({port, position[index_.at(source.from_node)], source.from_port,
                                     source.from_element, m.policy, m.queue_capacity});
      }
      out.nodes.push_back(std::move(resolved));
    }
    return out;
  }

  const PipelineDoc& doc_;
  const Registry& registry_;
  fs::path output_dir_;
  fs::path pipeline_dir_;
  std::vector<Diagnostic> diagnostics_;
  bool parse_failed_ = false;
  bool check_input_files_ = true;

  struct Matching {
    InputPolicy policy;
    size_t queue_capacity = kDefaultInputQueueCapacity;
    SourceLoc loc;  // where the policy was written (or the port's name)
  };
  std::vector<std::map<std::string, Matching>> policies_;          // per node, per connected input
  std::vector<std::map<std::string, std::string>> output_types_;  // per node, per input: its producer's type
  // Per node, per input: its connections with old numbered port names resolved to elements.
  std::vector<std::map<std::string, std::vector<InputSource>>> sources_;
  bool timed_ = false;

  std::vector<const NodeDecl*> nodes_;  // unique ids, file order
  std::vector<std::string> ids_;
  std::map<std::string, size_t> index_;
  std::vector<const StageEntry*> stages_;
  std::vector<ParamValues> params_;
  std::vector<Contract> contracts_;  // per node: its stage's contract, ports typed by parameters resolved
  std::vector<std::vector<size_t>> edges_;  // producer -> consumers
  std::optional<ResolvedProfiles> profiles_;  // node indices in file order until build()
};

}  // namespace

Contract node_contract(const Contract& contract, const ParamValues& params) {
  Contract out = contract;
  for (auto* ports : {&out.inputs, &out.outputs})
    for (PortSpec& port : *ports)
      if (!port.type_param.empty() && params.has(port.type_param))
        if (const auto* type = std::get_if<std::string>(&params.at(port.type_param))) port.type = *type;
  return out;
}

std::vector<NodeTopic> pipeline_topics(const ValidatedPipeline& pipeline) {
  std::vector<NodeTopic> topics;
  for (const ResolvedNode& node : pipeline.nodes) {
    if (!node.stage) continue;
    const Contract contract = node_contract(node.stage->info.contract, node.params);
    for (const TopicSpec& spec : contract.topics) {
      if (!node.params.has(spec.name_param)) continue;
      const auto& ports = spec.role == TopicSpec::Role::kPublish ? contract.inputs : contract.outputs;
      const PortSpec* port = find_port(ports, spec.port);
      topics.push_back({node.id, spec.role, std::get<std::string>(node.params.at(spec.name_param)),
                        port ? port->type : std::string(kAnyPacketType), node.loc});
    }
  }
  return topics;
}

std::vector<Diagnostic> check_topics(const std::vector<ValidatedPipeline>& pipelines) {
  // Per topic, the first publisher: every other endpoint of the topic is compared with it.
  std::map<std::string, NodeTopic> publishers;
  std::vector<NodeTopic> all;
  for (const ValidatedPipeline& p : pipelines)
    for (NodeTopic& t : pipeline_topics(p)) {
      if (t.role == TopicSpec::Role::kPublish) publishers.emplace(t.topic, t);
      all.push_back(std::move(t));
    }
  std::vector<Diagnostic> out;
  for (const NodeTopic& t : all) {
    const auto first = publishers.find(t.topic);
    if (first == publishers.end()) {
      if (t.role == TopicSpec::Role::kSubscribe) {
        Diagnostic d = error_diagnostic(kind::kTopic, t.loc, t.node_id, "topic",
                                        "node '" + t.node_id + "' subscribes to topic '" + t.topic +
                                            "', which no pipeline given publishes");
        d.severity = Severity::kWarning;
        out.push_back(std::move(d));
      }
      continue;
    }
    if (first->second.type == t.type) continue;
    const NodeTopic& p = first->second;
    out.push_back(error_diagnostic(kind::kTopic, t.loc, t.node_id, "type",
                                   "node '" + t.node_id + "' " +
                                       (t.role == TopicSpec::Role::kPublish ? "publishes" : "subscribes to") +
                                       " topic '" + t.topic + "' as '" + t.type + "', but node '" + p.node_id +
                                       "' (" + p.loc.str() + ") publishes it as '" + p.type + "'"));
  }
  return out;
}

std::string join_names(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  return out;
}

std::vector<std::string> port_names(const std::vector<PortSpec>& ports) {
  std::vector<std::string> names;
  for (const auto& p : ports) names.push_back(p.name);
  return names;
}

NodeParamsResult validate_node_params(const NodeDecl& node, const StageEntry& entry, const fs::path& pipeline_dir,
                                      const fs::path& output_dir, bool check_input_files) {
  NodeParamsResult result;
  const auto add = [&result](const char* kind, SourceLoc loc, std::string node_id, std::string key,
                             std::string message) {
    result.diagnostics.push_back(
        error_diagnostic(kind, std::move(loc), std::move(node_id), std::move(key), std::move(message)));
  };
  // An input path (kPath, kPathList) must name something that exists now, a glob must match;
  // an empty path means "not given". Stages mark the paths an earlier run may write (may_not_exist).
  const auto check_files = [&](const std::string& key, const ParamSpec& spec, const ParamValue& value,
                               const SourceLoc& loc) {
    if (!check_input_files || spec.may_not_exist) return;
    if (spec.type == ParamType::kPath) {
      if (const auto* path = std::get_if<std::string>(&value)) {
        if (std::string problem = missing_input(*path); !problem.empty())
          add(kind::kMissingFile, loc, node.id, key, problem);
      }
    } else if (spec.type == ParamType::kPathList) {
      if (const auto* paths = std::get_if<std::vector<std::string>>(&value)) {
        for (size_t e = 0; e < paths->size(); ++e)
          if (std::string problem = missing_input((*paths)[e]); !problem.empty())
            add(kind::kMissingFile, loc, node.id, key, "element " + std::to_string(e + 1) + ": " + problem);
      }
    }
  };
  const auto warn = [&result](const char* kind, SourceLoc loc, std::string node_id, std::string key,
                              std::string message) {
    result.diagnostics.push_back(
        error_diagnostic(kind, std::move(loc), std::move(node_id), std::move(key), std::move(message)));
    result.diagnostics.back().severity = Severity::kWarning;
  };
  const Contract& contract = entry.info.contract;
  ParamValues values;
  bool all_decoded = true;
  std::map<std::string, const ParamSetting*> given;  // by the parameter's name, whichever name was written
  for (const auto& [key, setting] : node.params) {
    const ParamSpec* spec = find_param(contract.params, key);
    if (!spec && (spec = find_param_by_alias(contract.params, key))) {
      if (auto both = node.params.find(spec->name); both != node.params.end()) {
        add(kind::kBadStructure, setting.key_loc.line ? setting.key_loc : setting.loc, node.id, key,
            "parameter '" + spec->name + "' is given twice: as '" + spec->name + "' at " +
                both->second.key_loc.str() + " and by its deprecated name '" + key + "' here; keep '" +
                spec->name + "'");
        all_decoded = false;
        continue;
      }
      warn(kind::kDeprecated, setting.key_loc.line ? setting.key_loc : setting.loc, node.id, key,
           deprecation_message("parameter", key, spec->name));
    }
    if (!spec) {
      std::vector<std::string> names;
      for (const auto& p : contract.params) names.push_back(p.name);
      add(kind::kUnknownKey, setting.key_loc.line ? setting.key_loc : setting.loc, node.id, key,
          with_suggestion("stage " + node.stage + " has no parameter '" + key + "' (parameters: " +
                              join_names(names) + ")",
                          nearest_name(key, names)));
      continue;
    }
    std::string error_kind, error_message;
    auto value = decode_param(*spec, setting.value, setting.base_dir, output_dir, error_kind, error_message);
    if (!value) {
      all_decoded = false;
      add(error_kind.empty() ? kind::kWrongType : error_kind.c_str(), setting.loc, node.id, key, error_message);
      continue;
    }
    given[spec->name] = &setting;
    check_files(key, *spec, *value, setting.loc);
    values.set(spec->name, std::move(*value));
  }
  for (const auto& spec : contract.params) {
    if (given.count(spec.name)) continue;
    if (spec.required) {
      all_decoded = false;
      add(kind::kMissingParam, node.loc, node.id, spec.name,
          "required parameter '" + spec.name + "' (" + to_string(spec.type) + ") is not set" +
              (spec.doc.empty() ? std::string() : ": " + spec.doc));
      continue;
    }
    ParamValue value = resolve_default_path(spec, pipeline_dir, output_dir);
    check_files(spec.name, spec, value, node.loc);
    values.set(spec.name, std::move(value));
  }
  // Cross checks assume every field holds a valid value.
  if (all_decoded && contract.check_params) {
    std::vector<ParamIssue> issues;
    try {
      issues = contract.check_params(values);
    } catch (...) {
      issues.push_back({"", "the stage's parameter check failed: " + internal::describe_current_exception().message});
    }
    for (const auto& issue : issues) {
      auto setting = given.find(issue.key);
      const SourceLoc where = setting != given.end() ? setting->second->loc : node.loc;
      if (issue.severity == IssueSeverity::kWarning) {
        warn(kind::kParamWarning, where, node.id, issue.key, issue.message);
      } else {
        add(kind::kOutOfRange, where, node.id, issue.key, issue.message);
      }
    }
  }
  result.values = std::move(values);
  return result;
}

std::optional<FrameTree> validate_frames(const std::vector<FrameEntry>& frames, std::vector<Diagnostic>& diagnostics) {
  std::vector<TransformDecl> list;
  for (const FrameEntry& e : frames) list.push_back(e.decl);
  const std::vector<TransformProblem> problems = check_transforms(list);
  for (const TransformProblem& p : problems)
    diagnostics.push_back(error_diagnostic(kind::kFrames, frames[p.index].loc, "", "frames", p.message));
  if (!problems.empty()) return std::nullopt;
  try {
    return FrameTree(list);
  } catch (const Error& e) {
    diagnostics.push_back(error_diagnostic(kind::kFrames, frames.empty() ? SourceLoc{} : frames.front().loc, "", "frames", e.what()));
    return std::nullopt;
  }
}

void check_frame_params(const NodeDecl& node, const StageEntry& entry, const ParamValues& values,
                        const FrameTree& tree, std::vector<Diagnostic>& diagnostics) {
  // The root of each declared frame (dynamic edges join like static ones: they will be there).
  std::map<std::string, std::string> parent;
  for (const TransformDecl& d : tree.declarations()) parent[d.transform.from_frame] = d.transform.to_frame;
  const auto root_of = [&parent](std::string frame) {
    for (auto it = parent.find(frame); it != parent.end(); it = parent.find(frame)) frame = it->second;
    return frame;
  };
  const ParamSpec* first = nullptr;  // the node's first frame parameter with a known frame
  std::string first_frame;
  for (const ParamSpec& spec : entry.info.contract.params) {
    if (!spec.frame_name || !values.has(spec.name)) continue;
    const auto* frame = std::get_if<std::string>(&values.at(spec.name));
    if (!frame || frame->empty()) continue;
    auto setting = node.params.find(spec.name);
    const SourceLoc where = setting != node.params.end() ? setting->second.loc : node.loc;
    if (tree.has_frame(*frame)) {
      if (!first) {
        first = &spec;
        first_frame = *frame;
      } else if (root_of(*frame) != root_of(first_frame)) {
        diagnostics.push_back(error_diagnostic(
            kind::kFrames, where, node.id, spec.name,
            "no chain of transforms joins frame '" + *frame + "' (parameter '" + spec.name + "', in the tree of '" +
                root_of(*frame) + "') and frame '" + first_frame + "' (parameter '" + first->name +
                "', in the tree of '" + root_of(first_frame) + "'): a gap in the frame tree"));
      }
      continue;
    }
    const std::vector<std::string> names = tree.frame_names();
    std::string message = "parameter '" + spec.name + "' names frame '" + *frame + "', which the pipeline's frame tree ";
    message += names.empty() ? "does not have: the pipeline declares no frames"
                             : "does not have (frames: " + join_names(names) + ")";
    message += "; declare it in the top-level 'frames:' block (e.g. {child: " + *frame +
               ", parent: body, translation: [...]}, or {child: body, parent: " + *frame +
               ", dynamic: true} for a transform a stage gives)";
    diagnostics.push_back(error_diagnostic(kind::kFrames, where, node.id, spec.name,
                                           with_suggestion(std::move(message), nearest_name(*frame, names))));
  }
}

ValidationResult validate_pipeline(const ParseResult& parsed, const Registry& registry,
                                   const ValidateOptions& options) {
  ValidationResult result = Validator(parsed, registry, options).run();
  result.variables = parsed.variables;
  return result;
}

}  // namespace visionpipe::core
