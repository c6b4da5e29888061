// visionpipe SDK: the one error channel.
//
// Every failure a stage or the core reports is a visionpipe::Error (or derives from it). A stage
// never aborts the process and never logs-and-continues: it throws. The executor catches the error,
// stops the run cleanly and reports it with the node id, plugin, frame index and this message.
//
// Two levels, as GStreamer does it: what() is the user message (what went wrong, expected vs
// actual, which file); detail() is for developers (source location of the throw).
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace visionpipe {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message, std::string detail = {})
      : std::runtime_error(message), detail_(std::move(detail)) {}
  const std::string& detail() const noexcept { return detail_; }

 private:
  std::string detail_;
};

namespace detail {
inline std::string source_location(const char* file, int line) {
  std::ostringstream os;
  os << file << ':' << line;
  return os.str();
}
}  // namespace detail

}  // namespace visionpipe

// Throw a visionpipe::Error whose message is built with operator<<, e.g.
//   VP_THROW("cannot read '" << path << "': not an image");
#define VP_THROW(message_stream)                                                        \
  do {                                                                                  \
    std::ostringstream vp_throw_os_;                                                    \
    vp_throw_os_ << message_stream;                                                     \
    throw ::visionpipe::Error(vp_throw_os_.str(),                                       \
                              ::visionpipe::detail::source_location(__FILE__, __LINE__)); \
  } while (false)

// Throw unless the condition holds. For checks on inputs from users, not for programming errors.
#define VP_CHECK(condition, message_stream) \
  do {                                      \
    if (!(condition)) VP_THROW(message_stream); \
  } while (false)
