// Running a validated pipeline in a child process, for the commands that run many (`compare`,
// `sweep`): a plugin that crashes (a segfault, an abort) takes only its own run down, and several
// runs may go on at once. The child sends what it measured back as a JSON file.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>

#include "cli.hpp"
#include "compare.hpp"
#include "visionpipe/core/validate.hpp"

namespace visionpipe::cli::compare {

// What limits each run (the commands' --frames, --threads, --max-in-flight).
struct RunLimits {
  std::optional<std::uint64_t> frames;
  int threads = 0;
  std::size_t max_in_flight = 0;
};

// A run started by start_child_run(): the child's process id and where its result will be.
struct ChildRun {
  pid_t pid = -1;
  std::filesystem::path result_file;
  bool interrupted = false;  // SIGINT passed on (once: a second one would kill it before its reports)
};

// Forks a child that runs `pipeline` into run.run_dir (its metrics.json, timing.json, trace.json)
// and writes its outcome to `result_file`. The parent must be single-threaded (it loads plugins and
// validates, but never runs a pipeline), so fork() without exec is safe. The child has a process
// group of its own (a Ctrl-C on the terminal reaches the parent only, which passes it on with
// interrupt_child_run) and dies with the parent. With a `log_file`, the child's stdout and stderr
// (its stages' log lines) go there instead of the terminal, for commands that run several at once.
// Returns nullopt, with run marked failed, when no process could be started.
std::optional<ChildRun> start_child_run(const GlobalOptions& global, const RunLimits& limits,
                                        const core::Registry& registry, const core::ValidatedPipeline& pipeline,
                                        const StopOnSignal& stop_on_signal, const std::filesystem::path& result_file,
                                        ComparedRun& run, const std::filesystem::path& log_file = {});

// Whether the child has ended (then `run` holds its outcome, or why it has none); never blocks.
bool poll_child_run(ChildRun& child, ComparedRun& run);

// Asks the child to stop after its frames in flight (SIGINT, once).
void interrupt_child_run(ChildRun& child);

// start_child_run, then wait for it, passing a Ctrl-C of the parent on.
void run_in_child(const GlobalOptions& global, const RunLimits& limits, const core::Registry& registry,
                  const core::ValidatedPipeline& pipeline, const StopOnSignal& stop_on_signal,
                  const std::filesystem::path& result_file, ComparedRun& run);

// A folder name from a pipeline's name: letters, digits, '.', '_' and '-' kept, the rest '_'.
std::string folder_name(const std::string& name);
// The pipeline's `name`, else its file's stem, as a folder name; made unique among `taken` with
// -2, -3, ... (and added to it).
std::string unique_run_name(const std::filesystem::path& file, std::set<std::string>& taken);

// "2026-12-12 23:01:02 UTC"
std::string utc_now();

}  // namespace visionpipe::cli::compare
