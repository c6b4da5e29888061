#include "process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace visionpipe::cli_test {

namespace {

using Clock = std::chrono::steady_clock;

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
}

pid_t spawn(const std::string& program, const std::vector<std::string>& args, int stdout_fd,
            int stderr_fd, const std::vector<int>& close_in_child) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, stdout_fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, stderr_fd, STDERR_FILENO);
  for (int fd : close_in_child) posix_spawn_file_actions_addclose(&actions, fd);
  // The child's signals start from the defaults, whatever the test runner did with them.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t defaults, empty;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigaddset(&defaults, SIGPIPE);
  sigemptyset(&empty);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  posix_spawnattr_setsigmask(&attributes, &empty);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);

  pid_t pid = 0;
  const int rc = ::posix_spawn(&pid, program.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (rc != 0) {
    errno = rc;
    fail("cannot start " + program);
  }
  return pid;
}

// Reads both descriptors until each reports end of file (or, for a terminal, EIO once the child
// is gone), then reaps the child.
ProcessResult collect(pid_t pid, int out_fd, int err_fd, std::chrono::milliseconds limit,
                      const std::function<void(pid_t, const std::string&)>& on_stderr) {
  ProcessResult result;
  const auto deadline = Clock::now() + limit;
  bool out_open = true, err_open = true;
  char buffer[4096];
  while (out_open || err_open) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) {
      ::kill(pid, SIGKILL);
      result.timed_out = true;
      break;
    }
    pollfd fds[2] = {{out_open ? out_fd : -1, POLLIN, 0}, {err_open ? err_fd : -1, POLLIN, 0}};
    const int n = ::poll(fds, 2, static_cast<int>(left.count()));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("poll");
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      const ssize_t got = ::read(fds[i].fd, buffer, sizeof buffer);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {  // end of file; EIO on a terminal whose other side closed
        (i == 0 ? out_open : err_open) = false;
        continue;
      }
      (i == 0 ? result.out : result.err).append(buffer, static_cast<size_t>(got));
      if (i == 1 && on_stderr) on_stderr(pid, result.err);
    }
  }
  ::close(out_fd);
  ::close(err_fd);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.killed_by = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + result.killed_by;
  return result;
}

}  // namespace

ProcessResult run_process(const std::string& program, const std::vector<std::string>& args,
                          std::chrono::milliseconds limit) {
  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0) fail("pipe");
  const pid_t pid = spawn(program, args, out_pipe[1], err_pipe[1], {});
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  return collect(pid, out_pipe[0], err_pipe[0], limit, {});
}

ProcessResult run_with_terminal_stderr(const std::string& program, const std::vector<std::string>& args,
                                       const std::function<void(pid_t, const std::string&)>& on_stderr,
                                       std::chrono::milliseconds limit) {
  int out_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) fail("pipe");
  int terminal = -1, terminal_child_side = -1;
  if (::openpty(&terminal, &terminal_child_side, nullptr, nullptr, nullptr) != 0) fail("openpty");
  ::fcntl(terminal, F_SETFD, FD_CLOEXEC);
  ::fcntl(terminal_child_side, F_SETFD, FD_CLOEXEC);
  const pid_t pid = spawn(program, args, out_pipe[1], terminal_child_side, {});
  ::close(out_pipe[1]);
  ::close(terminal_child_side);  // so that reading the terminal ends when the child exits
  return collect(pid, out_pipe[0], terminal, limit, on_stderr);
}

}  // namespace visionpipe::cli_test
