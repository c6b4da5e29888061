// `visionpipe plugins` and `visionpipe describe`: what is installed, and the stages' contracts.
//
// `describe --all` is the stage reference (docs/stages.md is its markdown): plugins and stages
// sorted by name, parameters in declaration order, no file paths, nothing that differs between
// machines or runs, so the committed file can be compared with a fresh one.
#include <algorithm>
#include <cctype>
#include <iostream>
#include <map>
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

// The checks column of describe's tables: the value checks, and whether a runtime profile may set it.
std::string checks_cell(const ParamSpec& spec) {
  std::vector<std::string> notes = check_docs(spec);
  if (spec.reconfigurable) notes.push_back("reconfigurable");
  return join(notes, ", ");
}

// A port's type as describe prints it: a type-generic port names the parameter that types it.
std::string port_type_text(const PortSpec& port) {
  return port.type_param.empty() ? port.type : "parameter " + port.type_param;
}

nlohmann::json port_to_json(const PortSpec& port, bool is_input) {
  nlohmann::json j = {{"name", port.name}, {"type", port.type}, {"doc", port.doc}};
  if (!port.type_param.empty()) j["type_param"] = port.type_param;
  if (is_input) {
    j["required"] = port.required;
    j["policy"] = to_string(port.policy.kind);
    if (port.policy.has_tolerance()) j["tolerance_ns"] = port.policy.tolerance_ns;
    j["array"] = port.array;
    j["queue"] = port.queue_capacity > 0 ? port.queue_capacity : kDefaultInputQueueCapacity;
  } else {
    j["array"] = port.array;
  }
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
                      {"deprecated_aliases", spec.deprecated_aliases},
                      {"reconfigurable", spec.reconfigurable}};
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

std::string allowed_cell(const ParamSpec& spec) {
  return spec.type == ParamType::kEnum ? join(spec.choices, "|") : format_range(spec);
}

nlohmann::json metric_to_json(const MetricSpec& metric) {
  return {{"name", metric.name}, {"unit", metric.unit}, {"goal", to_string(metric.goal)}, {"doc", metric.doc}};
}

nlohmann::json stage_to_json(const StageInfo& info) {
  nlohmann::json out = {{"name", info.name}, {"summary", info.summary}, {"deprecated_names", info.deprecated_names}};
  if (info.contract.is_source()) out["timed"] = info.contract.timed;
  out["inputs"] = nlohmann::json::array();
  for (const auto& p : info.contract.inputs) out["inputs"].push_back(port_to_json(p, true));
  out["outputs"] = nlohmann::json::array();
  for (const auto& p : info.contract.outputs) out["outputs"].push_back(port_to_json(p, false));
  out["params"] = nlohmann::json::array();
  for (const auto& p : info.contract.params) out["params"].push_back(param_to_json(p));
  out["metrics"] = nlohmann::json::array();
  for (const auto& m : info.contract.metrics) out["metrics"].push_back(metric_to_json(m));
  return out;
}

// The contract's tables, as `describe STAGE` prints them below the stage's and plugin's lines.
void print_contract_text(const Contract& contract, std::ostream& out) {
  out << "\ninputs:\n";
  if (contract.inputs.empty()) {
    out << (contract.timed ? "  none (a timed source: it stamps packets from its data)\n" : "  none (a source)\n");
  } else {
    TextTable t({"name", "type", "required", "policy", "doc"});
    for (const auto& p : contract.inputs)
      t.add_row({p.name + (p.array ? "[]" : ""), port_type_text(p), p.required ? "yes" : "no", policy_text(p.policy), p.doc});
    t.print(out, "  ");
  }
  out << "\noutputs:\n";
  if (contract.outputs.empty()) {
    out << "  none (a sink)\n";
  } else {
    TextTable t({"name", "type", "doc"});
    for (const auto& p : contract.outputs) t.add_row({p.name + (p.array ? ".k" : ""), port_type_text(p), p.doc});
    t.print(out, "  ");
  }
  out << "\nparameters:\n";
  if (contract.params.empty()) {
    out << "  none\n";
  } else {
    TextTable t({"name", "type", "default", "range/choices", "unit", "checks", "doc"});
    for (const auto& p : contract.params) {
      t.add_row({with_former_names(p.name, p.deprecated_aliases), to_string(p.type), default_cell(p),
                 or_dash(allowed_cell(p)), or_dash(p.unit),
                 or_dash(checks_cell(p)), p.doc});
    }
    t.print(out, "  ");
  }
  out << "\nmetrics:\n";
  if (contract.metrics.empty()) {
    out << "  none declared\n";
  } else {
    TextTable t({"name", "unit", "better", "doc"});
    for (const auto& m : contract.metrics) t.add_row({m.name, or_dash(m.unit), to_string(m.goal), m.doc});
    t.print(out, "  ");
  }
}

// --- markdown ---------------------------------------------------------------------------------

// Text in a table cell: '|' would end the cell, a line break the row; outside code, '<' would
// start an HTML tag.
std::string md_escape(const std::string& text, bool in_code) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else if (c == '<' && !in_code) out += "&lt;";
    else out += c;
  }
  return out;
}

std::string md_cell(const std::string& text) { return text.empty() ? "-" : md_escape(text, false); }

// Inline code; a backtick inside would end it, so such text is left as plain text.
std::string md_code(const std::string& text) {
  if (text.empty()) return "-";
  if (text.find('`') != std::string::npos) return md_cell(text);
  // Built with += : the one-expression concatenation trips GCC 12's false -Wrestrict warning.
  std::string code = "`";
  code += md_escape(text, true);
  code += '`';
  return code;
}

void md_table(std::ostream& out, const std::vector<std::string>& header,
              const std::vector<std::vector<std::string>>& rows) {
  out << "|";
  for (const auto& h : header) out << " " << h << " |";
  out << "\n|";
  for (size_t i = 0; i < header.size(); ++i) out << " --- |";
  out << "\n";
  for (const auto& row : rows) {
    out << "|";
    for (const auto& cell : row) out << " " << cell << " |";
    out << "\n";
  }
}

// GitHub's heading anchors: lower case, spaces to '-', punctuation other than '-' and '_' dropped.
std::string md_anchor(const std::string& heading) {
  std::string out;
  for (char c : heading) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '_') out += static_cast<char>(std::tolower(u));
    else if (c == ' ') out += '-';
  }
  return out;
}

using MdRows = std::vector<std::vector<std::string>>;

// "**Title**" and its table, or "**Title**: <when_empty>" when there are no rows.
void md_section(std::ostream& out, const std::string& title, const std::string& when_empty,
                const std::vector<std::string>& header, const MdRows& rows) {
  out << "**" << title << "**";
  if (rows.empty()) {
    out << ": " << when_empty << "\n\n";
    return;
  }
  out << "\n\n";
  md_table(out, header, rows);
  out << "\n";
}

// One stage's section of the reference.
void print_stage_markdown(const StageInfo& info, std::ostream& out) {
  const Contract& c = info.contract;
  out << "### " << info.name << "\n\n" << info.summary << "\n\n";
  if (!info.deprecated_names.empty())
    out << "Former names (accepted with a `deprecated` warning): " << md_code(join(info.deprecated_names, ", ")) << "\n\n";

  MdRows inputs, outputs, params, metrics;
  for (const auto& p : c.inputs)
    inputs.push_back({md_code(p.name + (p.array ? "[]" : "")), md_code(port_type_text(p)), p.required ? "yes" : "no",
                      md_cell(policy_text(p.policy)), md_cell(p.doc)});
  for (const auto& p : c.outputs) outputs.push_back({md_code(p.name + (p.array ? ".k" : "")), md_code(port_type_text(p)), md_cell(p.doc)});
  for (const auto& p : c.params) {
    params.push_back({md_code(with_former_names(p.name, p.deprecated_aliases)), md_cell(to_string(p.type)), p.required ? "(required)" : md_code(default_cell(p)),
                      md_cell(allowed_cell(p)), md_cell(p.unit), md_cell(checks_cell(p)),
                      md_cell(p.doc)});
  }
  for (const auto& m : c.metrics)
    metrics.push_back({md_code(m.name), md_cell(m.unit), md_cell(to_string(m.goal)), md_cell(m.doc)});

  md_section(out, "Inputs", c.timed ? "none (a timed source: it stamps packets from its data)" : "none (a source)",
             {"port", "type", "required", "policy", "doc"}, inputs);
  md_section(out, "Outputs", "none (a sink)", {"port", "type", "doc"}, outputs);
  md_section(out, "Parameters", "none", {"name", "type", "default", "range / choices", "unit", "checks", "doc"},
             params);
  md_section(out, "Metrics", "none declared", {"name", "unit", "better", "doc"}, metrics);
}

// --- the whole reference -----------------------------------------------------------------------

struct PluginStages {
  const core::PluginRecord* plugin;
  std::vector<const StageInfo*> stages;  // sorted by name
};

// Plugins sorted by name, each with its stages sorted by name.
std::vector<PluginStages> plugins_by_name(const core::Registry& registry) {
  std::vector<PluginStages> out;
  for (const auto& p : registry.plugins()) {
    PluginStages entry{&p, {}};
    for (const auto& name : p.stages)
      if (const core::StageEntry* stage = registry.find_stage(name)) entry.stages.push_back(&stage->info);
    std::sort(entry.stages.begin(), entry.stages.end(),
              [](const StageInfo* a, const StageInfo* b) { return a->name < b->name; });
    out.push_back(std::move(entry));
  }
  std::sort(out.begin(), out.end(),
            [](const PluginStages& a, const PluginStages& b) { return a.plugin->name < b.plugin->name; });
  return out;
}

struct PacketTypeEntry {
  const PacketTypeInfo* info;
  std::vector<std::string> registered_by;  // plugin names, sorted; empty: the SDK's own
};

std::vector<PacketTypeEntry> packet_types_by_name(const core::Registry& registry) {
  std::map<std::string, std::vector<std::string>> owners;
  for (const auto& p : registry.plugins())
    for (const auto& type : p.packet_types) owners[type].push_back(p.name);
  std::vector<PacketTypeEntry> out;
  for (const auto& t : registry.packet_types()) {
    std::vector<std::string> by = owners[t.name];
    std::sort(by.begin(), by.end());
    out.push_back({&t, std::move(by)});
  }
  std::sort(out.begin(), out.end(),
            [](const PacketTypeEntry& a, const PacketTypeEntry& b) { return a.info->name < b.info->name; });
  return out;
}

std::string registered_by_cell(const PacketTypeEntry& t) {
  return t.registered_by.empty() ? "SDK" : join(t.registered_by, ", ");
}

std::string reference_json(const core::Registry& registry) {
  nlohmann::json out;
  out["plugins"] = nlohmann::json::array();
  for (const auto& [plugin, stages] : plugins_by_name(registry)) {
    nlohmann::json j = {{"name", plugin->name},
                        {"version", plugin->version},
                        {"api_version", plugin->api_version},
                        {"description", plugin->description},
                        {"stages", nlohmann::json::array()}};
    for (const StageInfo* info : stages) j["stages"].push_back(stage_to_json(*info));
    out["plugins"].push_back(std::move(j));
  }
  out["packet_types"] = nlohmann::json::array();
  for (const auto& t : packet_types_by_name(registry))
    out["packet_types"].push_back({{"name", t.info->name},
                                   {"doc", t.info->doc},
                                   {"registered_by", t.registered_by},
                                   {"codec_layout", t.info->encode ? nlohmann::json(t.info->layout_version) : nlohmann::json()}});
  return out.dump(2) + "\n";
}

std::string reference_text(const core::Registry& registry) {
  std::ostringstream out;
  for (const auto& [plugin, stages] : plugins_by_name(registry)) {
    out << "plugin " << plugin->name << " " << plugin->version << " (API " << plugin->api_version << ")";
    if (!plugin->description.empty()) out << ": " << plugin->description;
    out << "\n";
    for (const StageInfo* info : stages) {
      out << "\n" << info->name << ": " << info->summary << "\n";
      print_contract_text(info->contract, out);
    }
    out << "\n";
  }
  out << "packet types:\n";
  TextTable t({"name", "registered by", "doc"});
  for (const auto& type : packet_types_by_name(registry))
    t.add_row({type.info->name, registered_by_cell(type), type.info->doc});
  t.print(out, "  ");
  return out.str();
}

std::string reference_markdown(const core::Registry& registry) {
  const std::vector<PluginStages> plugins = plugins_by_name(registry);
  std::ostringstream out;
  out << "# Stage reference\n\n"
         "<!-- Generated by `visionpipe describe --all --format markdown` from the plugins' contracts; "
         "do not edit. Regenerate: `cmake --build build --target stage-docs`. -->\n\n"
         "Every stage of the plugins built from this tree: its ports, parameters and declared "
         "metrics, printed from its contract (what `visionpipe validate` checks). The stage headers "
         "under `plugins/` say why and how; `visionpipe describe STAGE` prints one stage.\n\n"
         "Parameters of type `path` and `path_list` are relative to the pipeline file's folder, "
         "`output_path` ones to the run's `--output` folder. A metric's *better* column says "
         "which way is better (`lower`, `higher`, or `none`); a name with `{placeholder}` parts "
         "stands for one metric per integer value.\n\n";

  out << "## Plugins\n\n";
  MdRows rows;
  for (const auto& [plugin, stages] : plugins) {
    std::vector<std::string> links;
    for (const StageInfo* info : stages) {
      std::string link = "[";
      link += info->name;
      link += "](#";
      link += md_anchor(info->name);
      link += ')';
      links.push_back(std::move(link));
    }
    rows.push_back({md_code(plugin->name), md_cell(plugin->version), md_cell(plugin->description), join(links, ", ")});
  }
  md_table(out, {"plugin", "version", "description", "stages"}, rows);
  out << "\n";

  for (const auto& [plugin, stages] : plugins) {
    out << "## Plugin " << plugin->name << "\n\n";
    out << "Version " << plugin->version << ", plugin API " << plugin->api_version << ".";
    if (!plugin->description.empty()) out << " " << md_cell(plugin->description) << ".";
    out << "\n\n";
    for (const StageInfo* info : stages) print_stage_markdown(*info, out);
  }

  out << "## Packet types\n\n";
  rows.clear();
  for (const auto& t : packet_types_by_name(registry))
    rows.push_back({md_code(t.info->name), md_cell(registered_by_cell(t)), md_cell(t.info->doc)});
  md_table(out, {"type", "registered by", "doc"}, rows);
  return out.str();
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
  if (cmd.all) {
    // The reference must be whole: a plugin that did not load would silently be missing from it.
    if (!registry->errors().empty()) {
      for (const auto& e : registry->errors()) std::cerr << "visionpipe: error: " << e.message << "\n";
      std::cerr << "visionpipe: error: plugins failed to load; no stage reference written\n";
      return kExitFailure;
    }
    if (cmd.format == Format::kJson) return write_output(reference_json(*registry), cmd.output);
    if (cmd.format == Format::kMarkdown) return write_output(reference_markdown(*registry), cmd.output);
    return write_output(reference_text(*registry), cmd.output);
  }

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

  std::ostringstream out;
  if (cmd.format == Format::kJson) {
    nlohmann::json j = stage_to_json(info);
    j["plugin"] = {{"name", entry->plugin_name},
                   {"version", plugin ? plugin->version : ""},
                   {"file", entry->plugin_file.string()}};
    out << j.dump(2) << "\n";
  } else if (cmd.format == Format::kMarkdown) {
    print_stage_markdown(info, out);
  } else {
    out << with_former_names(info.name, info.deprecated_names) << ": " << info.summary << "\n";
    out << "plugin: " << entry->plugin_name;
    if (plugin) out << " " << plugin->version;
    if (!entry->plugin_file.empty()) out << " (" << entry->plugin_file.string() << ")";
    out << "\n";
    print_contract_text(info.contract, out);
  }
  return write_output(out.str(), cmd.output);
}

}  // namespace visionpipe::cli
