// Shared helpers of the CLI commands: plugin search path and registry, value formatting, tables.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "visionpipe/core/pipeline.hpp"
#include "visionpipe/io.hpp"

namespace visionpipe::cli {

namespace fs = std::filesystem;

namespace {

// Set from the signal handler; lock-free, so writing it there is async-signal-safe.
std::atomic<bool> g_stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_stop_signal(int signal_number) {
  g_stop_requested.store(true);
  // A second Ctrl-C kills the process the usual way, should a stage not return.
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  sigaction(signal_number, &default_action, nullptr);
  static const char kMessage[] = "\nvisionpipe: stopping after the frames in flight (again to force)\n";
  [[maybe_unused]] ssize_t n = ::write(STDERR_FILENO, kMessage, sizeof(kMessage) - 1);
}

}  // namespace

StopOnSignal::StopOnSignal() {
  g_stop_requested.store(false);
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
}

StopOnSignal::~StopOnSignal() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

const std::atomic<bool>* StopOnSignal::flag() const { return &g_stop_requested; }

void StopOnSignal::rearm_in_child() const {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

std::vector<fs::path> default_search_path(const GlobalOptions& global) {
  return core::default_plugin_dirs(global.executable);
}

std::unique_ptr<core::Registry> load_registry(const GlobalOptions& global, bool probe_in_child) {
  auto registry = std::make_unique<core::Registry>();
  // Still single-threaded here: each plugin is first tried in a child process, so one that crashes
  // while registering is reported, not the end of the command.
  registry->set_probe_in_child(probe_in_child);
  // default_plugin_dirs() lists the build/install folders only when they exist, so every folder
  // left that is missing was named by the user (VISIONPIPE_PLUGIN_PATH, --plugin-path): an error.
  // load_directories() skips a folder named twice.
  std::vector<fs::path> dirs = default_search_path(global);
  dirs.insert(dirs.end(), global.plugin_paths.begin(), global.plugin_paths.end());
  registry->load_directories(dirs, /*missing_ok=*/false);
  return registry;
}

void print_load_errors(const core::Registry& registry, std::ostream& out) {
  for (const auto& e : registry.errors()) out << "visionpipe: warning: " << e.message << "\n";
}

core::ValidationResult validate_file(const core::Registry& registry, const core::Variables& variables,
                                     const fs::path& pipeline, const std::vector<std::string>& overrides,
                                     const fs::path& output_dir, bool check_input_files) {
  const core::ParseResult parsed = core::load_pipeline(pipeline, overrides, variables);
  core::ValidateOptions options;
  options.output_dir = fs::absolute(output_dir);
  options.check_input_files = check_input_files;
  return core::validate_pipeline(parsed, registry, options);
}

std::string format_variables(const std::vector<core::VariableValue>& variables) {
  std::string out;
  for (const auto& v : variables) out += "${" + v.name + "} = " + v.value + " (" + v.origin + ")\n";
  return out;
}

nlohmann::json variables_to_json(const std::vector<core::VariableValue>& variables) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& v : variables) out.push_back({{"name", v.name}, {"value", v.value}, {"origin", v.origin}});
  return out;
}

int write_output(const std::string& text, const std::optional<fs::path>& output) {
  if (!output) {
    std::cout << text;
    return kExitOk;
  }
  try {
    write_file_atomically(*output, text);
  } catch (const std::exception& e) {
    std::cerr << "visionpipe: error: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

nlohmann::json param_value_to_json(const ParamValue& value) {
  return std::visit(
      [](const auto& v) -> nlohmann::json {
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<V, std::monostate>) return nullptr;
        else return v;
      },
      value);
}


const core::PluginRecord* find_plugin_record(const core::Registry& registry, const fs::path& file) {
  if (file.empty()) return nullptr;
  for (const auto& p : registry.plugins())
    if (p.file == file) return &p;
  return nullptr;
}

TextTable::TextTable(std::vector<std::string> header) { rows_.push_back(std::move(header)); }

void TextTable::add_row(std::vector<std::string> row) {
  row.resize(rows_[0].size());
  rows_.push_back(std::move(row));
}

void TextTable::print(std::ostream& out, const std::string& indent) const {
  std::vector<size_t> width(rows_[0].size(), 0);
  for (const auto& row : rows_)
    for (size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], row[i].size());
  for (const auto& row : rows_) {
    std::string line = indent;
    for (size_t i = 0; i < row.size(); ++i) {
      line += row[i];
      if (i + 1 < row.size()) line += std::string(width[i] - row[i].size() + 2, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << "\n";
  }
}

}  // namespace visionpipe::cli
