// Running the visionpipe binary from the CLI tests: arguments in, exit status and output out.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace visionpipe::cli_test {

struct ProcessResult {
  int exit_code = -1;      // the exit status, or 128 + signal number when killed by a signal
  int killed_by = 0;       // the signal that killed the process; 0 when it exited
  std::string out;         // stdout
  std::string err;         // stderr (on a terminal when run_with_terminal_stderr)
  bool timed_out = false;  // killed after the time limit
};

// Runs `program args...` with stdin from /dev/null, capturing stdout and stderr. Kills it and sets
// timed_out after `limit`.
ProcessResult run_process(const std::string& program, const std::vector<std::string>& args,
                          std::chrono::milliseconds limit = std::chrono::seconds(60));

// Like run_process, but stderr is a pseudo-terminal (so isatty(2) holds in the child). After each
// chunk read from the terminal, `on_stderr(pid, all_stderr_so_far)` may act on the child (e.g. send
// it a signal).
ProcessResult run_with_terminal_stderr(const std::string& program, const std::vector<std::string>& args,
                                       const std::function<void(pid_t, const std::string&)>& on_stderr,
                                       std::chrono::milliseconds limit = std::chrono::seconds(60));

}  // namespace visionpipe::cli_test
