// How the crash test plugins crash: for real, as a bug in a plugin would, whatever signal handler
// is installed (a sanitizer's SIGSEGV handler would otherwise turn the segfault into an exit status).
#pragma once

#include <csignal>
#include <cstdlib>
#include <string>

namespace visionpipe_test {

// Not instrumented: UBSan would stop the null store with its own report and exit status 1, and ASan
// would report the SEGV itself, before the plugin dies of the signal the tests expect.
[[noreturn]] __attribute__((no_sanitize("address", "undefined"))) inline void crash(const std::string& how) {
  if (how == "abort") std::abort();
  std::signal(SIGSEGV, SIG_DFL);
  volatile int* nowhere = nullptr;
  *nowhere = 1;  // NOLINT: the segfault is the point
  std::abort();  // not reached
}

}  // namespace visionpipe_test
