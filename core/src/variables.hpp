// Pipeline variables: `${name}` in any value of a pipeline or subgraph file, filled in when the
// file is loaded (see pipeline.hpp, "Variables"). Internal to the loader.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "visionpipe/core/diagnostic.hpp"
#include "visionpipe/core/pipeline.hpp"

namespace visionpipe::core::internal {

class VariableScope {
 public:
  VariableScope(Variables command_line, std::vector<Diagnostic>& diagnostics);

  // A file's `vars:` block (name: default, null for none). A name the command line, the
  // environment or an outer (extending) file already gave keeps that value: the file that extends
  // another, loaded first, declares first.
  void declare(const YAML::Node& block, const std::string& file, const std::filesystem::path& base_dir);

  // Every `${name}` in every scalar under `node` replaced in place (marks kept); `$${` is a literal
  // `${` (kept as `$${` with keep_escapes, for a subgraph file, whose own `$$` expansion follows).
  // An unset or unknown name, or a `${` not closed, is reported at the scalar with the node id and
  // key it sits under. `skip_top_key`: a top-level key not to look into (`vars`).
  void substitute(YAML::Node node, const std::string& file, const std::string& skip_top_key, bool keep_escapes);

  // One text (a --set value); false (and `error` says why) when a name cannot be filled in.
  bool substitute_text(std::string& text, std::string& error, bool keep_escapes = false);

  // `name`'s value as this scope sees it, without marking it used; nullopt and `problem` when none.
  std::optional<VariableValue> value_of(const std::string& name, std::string& problem) const;

  // The variables used so far, each once, with where their values came from.
  std::vector<VariableValue> used() const;

 private:
  struct Resolved {
    bool known = false;
    std::string value, origin, problem;
  };
  Resolved resolve(const std::string& name) const;
  void walk(YAML::Node node, const std::string& file, const std::string& node_id, const std::string& key,
            const std::string& skip_key, bool top);

  bool keep_escapes_ = false;
  Variables command_line_;
  struct Declared {
    YAML::Node value;  // null: declared without a default
    std::string origin;
    std::filesystem::path base_dir;
  };
  std::map<std::string, Declared> declared_;
  std::map<std::string, VariableValue> used_;
  std::vector<Diagnostic>& diagnostics_;
};

}  // namespace visionpipe::core::internal
