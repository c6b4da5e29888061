// visionpipe CLI: one function per command (`visionpipe <command>`), and what the commands share.
//
// main.cpp parses the command line with CLI11 and calls one cmd_*() function, whose return value
// is the process exit status (see the kExit* constants).
#pragma once

#include <signal.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "visionpipe/core/diagnostic.hpp"
#include "visionpipe/core/registry.hpp"
#include "visionpipe/core/validate.hpp"
#include "visionpipe/params.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace visionpipe::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;        // invalid pipeline, failed run, plugin load errors
inline constexpr int kExitUsage = 2;          // bad command line
inline constexpr int kExitInterrupted = 130;  // 128 + SIGINT: what shells report for Ctrl-C

enum class Format { kText, kJson, kMarkdown };  // markdown: `describe` only

struct GlobalOptions {
  std::filesystem::path executable;                 // this program, for the default plugin folders
  std::vector<std::filesystem::path> plugin_paths;  // --plugin-path, searched after the defaults
  bool verbose = false;
  core::Variables variables;  // --var name=value, for every pipeline a command loads
};

struct ValidateCommand {
  std::filesystem::path pipeline;
  // Further pipelines validated with it, as pipelines that run together: their topics between
  // processes (Contract::topics) are checked against each other (core::check_topics).
  std::vector<std::filesystem::path> more_pipelines;
  std::vector<std::string> overrides;  // --set node.key=value
  Format format = Format::kText;
  bool check_input_files = true;       // off with --no-file-checks
};

struct RunCommand {
  std::filesystem::path pipeline;
  std::vector<std::string> overrides;
  std::optional<std::uint64_t> frames;
  int threads = 0;                  // 0 = all cores
  bool realtime = false;           // timed pipelines: replay at the recorded rate
  bool live = false;               // timed pipelines: sources never wait; drops are counted
  size_t live_buffer = 1;
  std::size_t max_in_flight = 0;    // 0 = the executor's default
  std::filesystem::path output_dir = ".";
  std::optional<std::filesystem::path> trace_file;
  bool check_input_files = true;
};

// `visionpipe compare`: see compare.cpp.
struct CompareCommand {
  std::vector<std::filesystem::path> pipelines;
  std::vector<std::string> overrides;  // applied to every pipeline
  std::optional<std::uint64_t> frames;
  int threads = 0;
  std::size_t max_in_flight = 0;
  std::filesystem::path report_dir;
  bool allow_different_inputs = false;
  std::size_t images_per_folder = 4;
  bool check_input_files = true;
};

// `visionpipe sweep`: see sweep.cpp.
struct SweepCommand {
  std::vector<std::filesystem::path> pipelines;
  std::vector<std::pair<bool, std::string>> axes;  // in command-line order: {true: --over, false: --with}, "NODE.KEY=SPEC"
  std::vector<std::string> overrides;              // --set, applied to every run before the swept values
  std::optional<std::uint64_t> frames;
  int threads = 0;
  std::size_t max_in_flight = 0;
  std::size_t jobs = 1;
  std::size_t repeat = 1;
  std::optional<std::int64_t> seed;     // seeds are set only with --seed or --repeat > 1 (then S = 1 unless given)
  std::optional<std::size_t> samples;   // random points instead of the grid
  std::vector<std::string> plots;       // NODE.METRIC charted; default: every metric with a goal
  std::vector<std::string> references;  // NODE.METRIC=VALUE[:LABEL] lines on its charts
  std::filesystem::path report_dir;
  bool check_input_files = true;
};

struct PluginsCommand {
  Format format = Format::kText;
};

struct DescribeCommand {
  std::string stage;   // empty with `all`
  bool all = false;    // every installed stage: the stage reference (docs/stages.md)
  Format format = Format::kText;
  std::optional<std::filesystem::path> output;  // default: stdout
};

// `data list|verify [DIR] [--dataset NAME]...`: the data set catalogue (share/datasets.yaml).
struct DataCommand {
  bool verify = false;                          // else list
  std::optional<std::filesystem::path> folder;  // default: ${data} as the pipelines see it
  std::vector<std::string> datasets;            // --dataset; default: every set (verify: those present)
  std::optional<std::filesystem::path> catalogue;
  Format format = Format::kText;
};

struct GraphCommand {
  std::filesystem::path pipeline;
  std::vector<std::string> overrides;
  std::optional<std::filesystem::path> output;  // .dot/.gv: DOT; .svg/.png/.pdf: rendered by `dot`
};

struct SchemaCommand {
  std::optional<std::filesystem::path> output;  // default: stdout
};

// `visionpipe launch GROUP.yaml`: see launch.cpp.
struct LaunchCommand {
  std::filesystem::path group;
  std::filesystem::path output_dir = ".";  // each pipeline's output: DIR/<name>
};

// `visionpipe complete ...` (hidden): the words of the bash completion; see complete.cpp.
struct CompleteCommand {
  enum class What { kCommands, kOptions, kStages, kNodes };
  What what = What::kCommands;
  std::vector<std::string> command;                 // kCommands, kOptions: a sub-command's path (data list)
  std::vector<std::filesystem::path> pipelines;     // kNodes
  const CLI::App* app = nullptr;                    // the whole command line's tree (main.cpp)
  // The values of enumerated options (--format), which CLI11's transformers do not expose.
  std::map<const CLI::Option*, std::vector<std::string>> choices;
};

int cmd_validate(const GlobalOptions& global, const ValidateCommand& cmd);
int cmd_run(const GlobalOptions& global, const RunCommand& cmd);
int cmd_compare(const GlobalOptions& global, const CompareCommand& cmd);
int cmd_sweep(const GlobalOptions& global, const SweepCommand& cmd);
int cmd_plugins(const GlobalOptions& global, const PluginsCommand& cmd);
int cmd_describe(const GlobalOptions& global, const DescribeCommand& cmd);
int cmd_graph(const GlobalOptions& global, const GraphCommand& cmd);
int cmd_schema(const GlobalOptions& global, const SchemaCommand& cmd);
int cmd_launch(const GlobalOptions& global, const LaunchCommand& cmd);
int cmd_data(const GlobalOptions& global, const DataCommand& cmd);
int cmd_complete(const GlobalOptions& global, const CompleteCommand& cmd);

// --- shared helpers (common.cpp) -------------------------------------------------------------

// The folders plugins are loaded from, in order: default_plugin_dirs(executable), then --plugin-path.
std::vector<std::filesystem::path> default_search_path(const GlobalOptions& global);

// Routes SIGINT and SIGTERM to a stop flag while it lives (run, compare); restores the previous
// handlers after. A second signal kills the process the usual way, should a stage not return.
class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  const std::atomic<bool>* flag() const;
  bool requested() const { return flag()->load(); }
  // In a forked child, first thing: the handler again, the flag left as it is. A Ctrl-C that the
  // parent caught just before the fork has put the default action back ("again to force"), which
  // the child inherits; the parent's SIGINT passed on would then kill the run, not stop it.
  void rearm_in_child() const;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

// A registry with every plugin of the search path loaded. A missing folder named by the user
// (--plugin-path, VISIONPIPE_PLUGIN_PATH) is a load error. Load errors are recorded, never thrown.
// Each plugin is first tried in a child process unless probe_in_child is false (the completion,
// which must answer quickly and only lists names).
std::unique_ptr<core::Registry> load_registry(const GlobalOptions& global, bool probe_in_child = true);

// Load errors as warnings ("visionpipe: warning: ..."), for commands other than `plugins`.
void print_load_errors(const core::Registry& registry, std::ostream& out);

// Parse the pipeline file with its --set overrides and check it against the registry's contracts
// (plugin load errors are among the diagnostics: validate_pipeline reports them), input files
// included unless check_input_files is false.
// "${data} = /srv/data (VISIONPIPE_DATA)", one line each, for the variables a pipeline used.
std::string format_variables(const std::vector<core::VariableValue>& variables);
nlohmann::json variables_to_json(const std::vector<core::VariableValue>& variables);

core::ValidationResult validate_file(const core::Registry& registry, const core::Variables& variables,
                                     const std::filesystem::path& pipeline,
                                     const std::vector<std::string>& overrides,
                                     const std::filesystem::path& output_dir, bool check_input_files);

// `text` on stdout, or written atomically to `output` (temporary file, then renamed). The exit
// status: kExitFailure, with the reason on stderr, when the file cannot be written.
int write_output(const std::string& text, const std::optional<std::filesystem::path>& output);

nlohmann::json param_value_to_json(const ParamValue& value);
// "[16, 1024]", ">= 0", "<= 1", or "" when unbounded.
using core::format_range;  // the validator's, so messages and describe print bounds alike
// The record of the plugin loaded from `file`, or nullptr (host stages have no file).
const core::PluginRecord* find_plugin_record(const core::Registry& registry,
                                             const std::filesystem::path& file);

// A plain text table: columns padded to their widest cell, two spaces apart.
class TextTable {
 public:
  explicit TextTable(std::vector<std::string> header);
  void add_row(std::vector<std::string> row);
  void print(std::ostream& out, const std::string& indent = "") const;
  bool empty() const { return rows_.empty(); }

 private:
  std::vector<std::vector<std::string>> rows_;  // rows_[0] is the header
};

}  // namespace visionpipe::cli
