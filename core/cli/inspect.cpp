// `visionpipe plugins` and `visionpipe describe STAGE`: what is installed, and one stage's contract.
#include <iostream>
#include <sstream>

#include "cli.hpp"

namespace visionpipe::cli {

namespace fs = std::filesystem;

namespace {

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

std::vector<std::string> check_docs(const ParamSpec& spec) {
  std::vector<std::string> docs;
  for (const auto& c : spec.checks) docs.push_back(c.doc);
  return docs;
}

nlohmann::json port_to_json(const PortSpec& port, bool is_input) {
  nlohmann::json j = {{"name", port.name}, {"type", port.type}, {"doc", port.doc}};
  if (is_input) j["required"] = port.required;
  return j;
}

nlohmann::json param_to_json(const ParamSpec& spec) {
  nlohmann::json j = {{"name", spec.name},
                      {"type", to_string(spec.type)},
                      {"required", spec.required},
                      {"default", param_value_to_json(spec.default_value)},
                      {"unit", spec.unit},
                      {"doc", spec.doc},
                      {"checks", check_docs(spec)},
                      {"deprecated_aliases", spec.deprecated_aliases}};
  j["min"] = spec.min ? nlohmann::json(*spec.min) : nlohmann::json(nullptr);
  j["max"] = spec.max ? nlohmann::json(*spec.max) : nlohmann::json(nullptr);
  if (spec.type == ParamType::kEnum) j["choices"] = spec.choices;
  return j;
}

// A stage or parameter with its former names, which pipelines may still use for one release.
std::string with_former_names(const std::string& name, const std::vector<std::string>& former) {
  return former.empty() ? name : name + " (formerly " + join(former, ", ") + ")";
}

// Empty cells would make the columns hard to follow.
std::string or_dash(const std::string& cell) { return cell.empty() ? "-" : cell; }

std::string default_cell(const ParamSpec& spec) {
  if (spec.required) return "(required)";
  if (const auto* s = std::get_if<std::string>(&spec.default_value); s && s->empty()) return "\"\"";
  return format_value(spec.default_value);
}

}  // namespace

int cmd_plugins(const GlobalOptions& global, const PluginsCommand& cmd) {
  const auto registry = load_registry(global);
  std::vector<fs::path> search_path = default_search_path(global);
  search_path.insert(search_path.end(), global.plugin_paths.begin(), global.plugin_paths.end());

  if (cmd.format == Format::kJson) {
    nlohmann::json out;
    out["search_path"] = nlohmann::json::array();
    for (const auto& d : search_path) out["search_path"].push_back(d.string());
    out["plugins"] = nlohmann::json::array();
    for (const auto& p : registry->plugins()) {
      nlohmann::json stages = nlohmann::json::array();
      for (const auto& name : p.stages) {
        const core::StageEntry* entry = registry->find_stage(name);
        stages.push_back({{"name", name},
                          {"summary", entry ? entry->info.summary : ""},
                          {"deprecated_names", entry ? entry->info.deprecated_names : std::vector<std::string>{}}});
      }
      out["plugins"].push_back({{"file", p.file.string()},
                                {"name", p.name},
                                {"version", p.version},
                                {"api_version", p.api_version},
                                {"description", p.description},
                                {"stages", stages},
                                {"packet_types", p.packet_types}});
    }
    out["errors"] = nlohmann::json::array();
    for (const auto& e : registry->errors())
      out["errors"].push_back({{"file", e.file.string()}, {"message", e.message}});
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << "search path:\n";
    for (const auto& d : search_path) std::cout << "  " << d.string() << "\n";
    if (registry->plugins().empty()) std::cout << "\nno plugins found\n";
    for (const auto& p : registry->plugins()) {
      std::cout << "\n" << p.name << " " << p.version << " (API " << p.api_version << ")";
      if (!p.description.empty()) std::cout << ": " << p.description;
      std::cout << "\n  file: " << p.file.string() << "\n";
      if (!p.packet_types.empty()) std::cout << "  packet types: " << join(p.packet_types, ", ") << "\n";
      TextTable stages({"stage", "summary"});
      for (const auto& name : p.stages) {
        const core::StageEntry* entry = registry->find_stage(name);
        stages.add_row({entry ? with_former_names(name, entry->info.deprecated_names) : name,
                        entry ? entry->info.summary : ""});
      }
      if (stages.empty()) std::cout << "  (no stages)\n";
      else stages.print(std::cout, "  ");
    }
    if (!registry->errors().empty()) {
      std::cout << "\nload errors:\n";
      for (const auto& e : registry->errors()) std::cout << "  " << e.message << "\n";
    }
  }
  return registry->errors().empty() ? kExitOk : kExitFailure;
}

int cmd_describe(const GlobalOptions& global, const DescribeCommand& cmd) {
  const auto registry = load_registry(global);
  print_load_errors(*registry, std::cerr);
  const core::StageEntry* entry = registry->find_stage(cmd.stage);
  if (!entry) {
    std::cerr << "visionpipe: error: unknown stage '" << cmd.stage << "'";
    const std::string suggestion = core::nearest_name(cmd.stage, registry->stage_names());
    if (!suggestion.empty()) std::cerr << "; did you mean '" << suggestion << "'?";
    std::cerr << " (`visionpipe plugins` lists the installed stages)\n";
    return kExitFailure;
  }
  const StageInfo& info = entry->info;
  const core::PluginRecord* plugin = find_plugin_record(*registry, entry->plugin_file);
  if (info.name != cmd.stage)
    std::cerr << "visionpipe: warning: stage '" << cmd.stage << "' is deprecated: use '" << info.name
              << "' (the old name goes in the next release); describing " << info.name << "\n";

  if (cmd.format == Format::kJson) {
    nlohmann::json out = {{"name", info.name}, {"summary", info.summary}, {"deprecated_names", info.deprecated_names}};
    out["plugin"] = {{"name", entry->plugin_name},
                     {"version", plugin ? plugin->version : ""},
                     {"file", entry->plugin_file.string()}};
    out["inputs"] = nlohmann::json::array();
    for (const auto& p : info.contract.inputs) out["inputs"].push_back(port_to_json(p, true));
    out["outputs"] = nlohmann::json::array();
    for (const auto& p : info.contract.outputs) out["outputs"].push_back(port_to_json(p, false));
    out["params"] = nlohmann::json::array();
    for (const auto& p : info.contract.params) out["params"].push_back(param_to_json(p));
    std::cout << out.dump(2) << "\n";
    return kExitOk;
  }

  std::cout << with_former_names(info.name, info.deprecated_names) << ": " << info.summary << "\n";
  std::cout << "plugin: " << entry->plugin_name;
  if (plugin) std::cout << " " << plugin->version;
  if (!entry->plugin_file.empty()) std::cout << " (" << entry->plugin_file.string() << ")";
  std::cout << "\n";

  std::cout << "\ninputs:\n";
  if (info.contract.inputs.empty()) {
    std::cout << "  none (a source)\n";
  } else {
    TextTable t({"name", "type", "required", "doc"});
    for (const auto& p : info.contract.inputs) t.add_row({p.name, p.type, p.required ? "yes" : "no", p.doc});
    t.print(std::cout, "  ");
  }
  std::cout << "\noutputs:\n";
  if (info.contract.outputs.empty()) {
    std::cout << "  none (a sink)\n";
  } else {
    TextTable t({"name", "type", "doc"});
    for (const auto& p : info.contract.outputs) t.add_row({p.name, p.type, p.doc});
    t.print(std::cout, "  ");
  }
  std::cout << "\nparameters:\n";
  if (info.contract.params.empty()) {
    std::cout << "  none\n";
  } else {
    TextTable t({"name", "type", "default", "range/choices", "unit", "checks", "doc"});
    for (const auto& p : info.contract.params) {
      const std::string allowed = p.type == ParamType::kEnum ? join(p.choices, "|") : format_range(p);
      t.add_row({with_former_names(p.name, p.deprecated_aliases), to_string(p.type), default_cell(p), or_dash(allowed), or_dash(p.unit),
                 or_dash(join(check_docs(p), ", ")), p.doc});
    }
    t.print(std::cout, "  ");
  }
  return kExitOk;
}

}  // namespace visionpipe::cli
