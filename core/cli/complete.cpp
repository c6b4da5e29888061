// `visionpipe complete ...`: the words the bash completion (share/bash-completion/completions/
// visionpipe) offers, one per line on stdout. Hidden from --help: a tool's interface, not a user's.
//
//   complete commands [COMMAND...]  the sub-commands (of COMMAND: `complete commands data`)
//   complete options [COMMAND...]   COMMAND's options and those of the commands above it (without
//                               COMMAND: the global ones only), one a line: NAME<TAB>ARG<TAB>CHOICES,
//                               ARG empty for a flag, else the value's type name (N, DIR, FILE,
//                               NODE.KEY=VALUE, ...); CHOICES the values of an enumerated option
//   complete stages             the installed stages' registry names
//   complete nodes FILE...      NODE.KEY for every parameter of every node of the pipelines (after
//                               `extends` and subgraphs), as --set, --over and --with name them
//
// The commands and options come from the CLI11 tree main.cpp builds, so they cannot drift from
// what the parser accepts. A pipeline that does not parse completes as far as it was read.
#include <algorithm>
#include <iostream>
#include <set>

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "visionpipe/core/pipeline.hpp"

namespace visionpipe::cli {

namespace {

// The visible sub-commands: a hidden one (no group, as `complete` itself) is not offered.
std::vector<const CLI::App*> visible_commands(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App* sub) { return !sub->get_group().empty(); });
}

// "N:N >= 1" -> "N": CLI11 appends the validators' descriptions to the type name.
std::string value_type_name(const CLI::Option& option) {
  const std::string full = option.get_type_name();
  return full.substr(0, full.find(':'));
}

void print_options(const CLI::App& command, const CompleteCommand& cmd) {
  for (const CLI::Option* option : command.get_options()) {
    if (!option->nonpositional() || option->get_group().empty()) continue;
    const bool is_flag = option->get_type_size_max() == 0;
    std::string choices;
    if (const auto found = cmd.choices.find(option); found != cmd.choices.end())
      for (const auto& choice : found->second) choices += (choices.empty() ? "" : " ") + choice;
    std::vector<std::string> names;
    for (const auto& name : option->get_snames()) names.push_back("-" + name);
    for (const auto& name : option->get_lnames()) names.push_back("--" + name);
    for (const auto& name : names)
      std::cout << name << "\t" << (is_flag ? "" : value_type_name(*option)) << "\t" << choices << "\n";
  }
}

// The command at `path` below the top level, with the commands above it (top level first); empty
// with the unknown name on stderr when there is none.
std::vector<const CLI::App*> command_chain(const CLI::App& app, const std::vector<std::string>& path) {
  std::vector<const CLI::App*> chain = {&app};
  for (const auto& name : path) {
    const CLI::App* next = nullptr;
    for (const CLI::App* sub : visible_commands(*chain.back()))
      if (sub->get_name() == name) next = sub;
    if (!next) {
      std::cerr << "visionpipe: error: complete: unknown command '" << name << "'\n";
      return {};
    }
    chain.push_back(next);
  }
  return chain;
}

int complete_commands(const CompleteCommand& cmd) {
  const std::vector<const CLI::App*> chain = command_chain(*cmd.app, cmd.command);
  if (chain.empty()) return kExitFailure;
  for (const CLI::App* sub : visible_commands(*chain.back())) std::cout << sub->get_name() << "\n";
  return kExitOk;
}

int complete_options(const CompleteCommand& cmd) {
  const std::vector<const CLI::App*> chain = command_chain(*cmd.app, cmd.command);
  if (chain.empty()) return kExitFailure;
  // The command's own first; the ones above are accepted after its name too (fallthrough).
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) print_options(**it, cmd);
  return kExitOk;
}

int complete_nodes(const GlobalOptions& global, const CompleteCommand& cmd) {
  const auto registry = load_registry(global, /*probe_in_child=*/false);
  std::set<std::string> keys;
  for (const auto& file : cmd.pipelines) {
    const core::ParseResult parsed = core::load_pipeline(file);
    for (const core::NodeDecl& node : parsed.doc.nodes) {
      // Every declared parameter, set in the file or not; a stage that is not installed offers
      // the parameters the file sets.
      if (const core::StageEntry* entry = registry->find_stage(node.stage))
        for (const ParamSpec& spec : entry->info.contract.params) keys.insert(node.id + "." + spec.name);
      for (const auto& [key, setting] : node.params) keys.insert(node.id + "." + key);
    }
  }
  for (const auto& key : keys) std::cout << key << "\n";
  return kExitOk;
}

}  // namespace

int cmd_complete(const GlobalOptions& global, const CompleteCommand& cmd) {
  switch (cmd.what) {
    case CompleteCommand::What::kCommands:
      return complete_commands(cmd);
    case CompleteCommand::What::kOptions:
      return complete_options(cmd);
    case CompleteCommand::What::kStages: {
      const auto registry = load_registry(global, /*probe_in_child=*/false);
      for (const auto& name : registry->stage_names()) std::cout << name << "\n";
      return kExitOk;
    }
    case CompleteCommand::What::kNodes:
      return complete_nodes(global, cmd);
  }
  return kExitUsage;
}

}  // namespace visionpipe::cli
