// Pipeline variables (see variables.hpp and pipeline.hpp, "Variables").
#include "variables.hpp"

#include <cctype>
#include <cstdlib>
#include <system_error>

namespace visionpipe::core::internal {

namespace fs = std::filesystem;

namespace {

bool is_name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

bool is_variable_name(const std::string& name) {
  if (name.empty() || !is_name_start(name[0])) return false;
  for (char c : name)
    if (!is_name_char(c)) return false;
  return true;
}

std::string environment_name(const std::string& name) {
  std::string env = "VISIONPIPE_";
  for (char c : name) env += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return env;
}

// `data` names a folder: a relative one is taken where it was given (the current directory for
// --var and the environment, the declaring file's folder for a file's default), so that it means
// the same in every file that uses it.
std::string as_folder(const std::string& value, const fs::path& base) {
  const fs::path p(value);
  if (value.empty() || p.is_absolute()) return value;
  return (base / p).lexically_normal().string();
}

fs::path current_directory() {
  std::error_code ec;
  fs::path cwd = fs::current_path(ec);
  return ec ? fs::path(".") : cwd;
}

// $XDG_DATA_HOME/visionpipe/data, else ~/.local/share/visionpipe/data.
std::string builtin_data_folder() {
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg && fs::path(xdg).is_absolute())
    return (fs::path(xdg) / "visionpipe" / "data").string();
  if (const char* home = std::getenv("HOME"); home && *home)
    return (fs::path(home) / ".local" / "share" / "visionpipe" / "data").string();
  return {};
}

}  // namespace

VariableScope::VariableScope(Variables command_line, std::vector<Diagnostic>& diagnostics)
    : command_line_(std::move(command_line)), diagnostics_(diagnostics) {}

void VariableScope::declare(const YAML::Node& block, const std::string& file, const fs::path& base_dir) {
  auto add = [&](const YAML::Mark& mark, const std::string& key, const std::string& message) {
    Diagnostic d;
    d.kind = kind::kVariable;
    d.loc = {file, mark.line >= 0 ? mark.line + 1 : 0, mark.column >= 0 ? mark.column + 1 : 0};
    d.key = key;
    d.message = message;
    diagnostics_.push_back(std::move(d));
  };
  if (block.IsNull()) return;
  if (!block.IsMap()) {
    add(block.Mark(), "vars", "'vars' must be a mapping of name: default value (null: no default)");
    return;
  }
  for (const auto& entry : block) {
    const std::string name = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
    if (!is_variable_name(name)) {
      add(entry.first.Mark(), name,
          "a variable name is letters, digits and '_', not starting with a digit; got '" + name + "'");
      continue;
    }
    if (!entry.second.IsScalar() && !entry.second.IsNull()) {
      add(entry.second.Mark(), name,
          "variable '" + name + "': its default must be one value (a text), or null for none");
      continue;
    }
    if (declared_.count(name)) continue;  // an extending file, loaded first, declared it
    const YAML::Mark mark = entry.first.Mark();
    declared_[name] = {entry.second, file + ":" + std::to_string(mark.line + 1), base_dir};
  }
}

VariableScope::Resolved VariableScope::resolve(const std::string& name) const {
  Resolved r;
  const bool is_data = name == "data";
  if (auto it = command_line_.find(name); it != command_line_.end()) {
    r.known = true;
    r.value = is_data ? as_folder(it->second, current_directory()) : it->second;
    r.origin = "--var " + name;
    return r;
  }
  const auto declared = declared_.find(name);
  const std::string env_name = environment_name(name);
  if (declared != declared_.end() || is_data) {
    if (const char* env = std::getenv(env_name.c_str()); env && *env) {
      r.known = true;
      r.value = is_data ? as_folder(env, current_directory()) : std::string(env);
      r.origin = env_name;
      return r;
    }
  }
  if (declared != declared_.end()) {
    if (declared->second.value.IsScalar()) {
      r.known = true;
      r.value = declared->second.value.Scalar();
      if (is_data) r.value = as_folder(r.value, declared->second.base_dir);
      r.origin = "the default at " + declared->second.origin;
      return r;
    }
    r.problem = "variable '" + name + "' (declared at " + declared->second.origin +
                ") has no default: give --var " + name + "=VALUE or set " + env_name;
    return r;
  }
  if (is_data) {
    r.value = builtin_data_folder();
    if (!r.value.empty()) {
      r.known = true;
      r.origin = "the built-in default; set --var data=DIR or VISIONPIPE_DATA";
      return r;
    }
    r.problem = "variable 'data' is not set and there is no home folder for its default: give --var data=DIR or "
                "set VISIONPIPE_DATA";
    return r;
  }
  r.problem = "unknown variable '" + name + "': declare it under 'vars:' (" + name +
              ": default) or give --var " + name + "=VALUE";
  return r;
}

bool VariableScope::substitute_text(std::string& text, std::string& error, bool keep_escapes) {
  if (text.find('$') == std::string::npos) return true;
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text.compare(i, 3, "$${") == 0) {  // a literal `${`
      out += keep_escapes ? "$${" : "${";
      i += 2;
      continue;
    }
    if (text.compare(i, 2, "${") != 0) {
      out += text[i];
      continue;
    }
    const size_t close = text.find('}', i + 2);
    if (close == std::string::npos) {
      error = "'${' is not closed by '}' in '" + text + "' (write $${ for a literal ${)";
      return false;
    }
    const std::string name = text.substr(i + 2, close - i - 2);
    if (!is_variable_name(name)) {
      error = "'${" + name + "}' is not a variable name (letters, digits and '_', not starting with a digit)";
      return false;
    }
    const Resolved r = resolve(name);
    if (!r.known) {
      error = r.problem;
      return false;
    }
    used_.try_emplace(name, VariableValue{name, r.value, r.origin});
    out += r.value;
    i = close;
  }
  text = std::move(out);
  return true;
}

void VariableScope::walk(YAML::Node node, const std::string& file, const std::string& node_id,
                         const std::string& key, const std::string& skip_key, bool top) {
  if (node.IsScalar()) {
    std::string text = node.Scalar();
    if (text.find("${") == std::string::npos) return;
    std::string error;
    if (substitute_text(text, error, keep_escapes_)) {
      node = text;
      // Typed by what it now says: `"${size}"` is quoted only because YAML's flow syntax needs it.
      node.SetTag("?");
    } else {
      Diagnostic d;
      d.kind = kind::kVariable;
      const YAML::Mark mark = node.Mark();
      d.loc = {file, mark.line >= 0 ? mark.line + 1 : 0, mark.column >= 0 ? mark.column + 1 : 0};
      d.node_id = node_id;
      d.key = key;
      d.message = error;
      diagnostics_.push_back(std::move(d));
    }
    return;
  }
  if (node.IsSequence()) {
    for (YAML::Node item : node) walk(item, file, node_id, key, skip_key, false);
    return;
  }
  if (!node.IsMap()) return;
  std::string id = node_id;
  const YAML::Node& read_only = node;  // a non-const operator[] would add the key
  if (const YAML::Node own = read_only["id"]; own && own.IsScalar()) id = own.Scalar();
  for (auto entry : node) {
    const std::string name = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
    if (top && name == skip_key) continue;
    walk(entry.second, file, id, name, skip_key, false);
  }
}

void VariableScope::substitute(YAML::Node node, const std::string& file, const std::string& skip_top_key,
                               bool keep_escapes) {
  keep_escapes_ = keep_escapes;
  walk(node, file, "", "", skip_top_key, true);
  keep_escapes_ = false;
}

std::optional<VariableValue> VariableScope::value_of(const std::string& name, std::string& problem) const {
  const Resolved r = resolve(name);
  if (!r.known) {
    problem = r.problem;
    return std::nullopt;
  }
  return VariableValue{name, r.value, r.origin};
}

std::vector<VariableValue> VariableScope::used() const {
  std::vector<VariableValue> out;
  for (const auto& [name, value] : used_) out.push_back(value);
  return out;
}

}  // namespace visionpipe::core::internal
