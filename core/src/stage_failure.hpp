// Internal to the core: what a stage threw, in one form, for the executor and the one-stage test
// harness alike. Whatever a stage throws (visionpipe::Error, cv::Exception from CV_Assert,
// std::bad_alloc, any std::exception, a non-exception) becomes a user message plus a developer
// detail, and reaches the user as the same node/stage/plugin/frame line (RunFailure::str()).
#pragma once

#include <string>

namespace visionpipe::core::internal {

struct CaughtError {
  std::string message;  // the original message: Error::what(), cv::Exception::err, what()
  std::string detail;   // where it was thrown when known (file:line), else the exception's type
};

// Call only inside a catch block. Copies everything out of the exception object, which may live
// in a plugin library.
CaughtError describe_current_exception();

}  // namespace visionpipe::core::internal
