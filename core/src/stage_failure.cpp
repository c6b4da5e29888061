#include "stage_failure.hpp"

#include <cxxabi.h>

#include <cstdlib>
#include <exception>
#include <memory>
#include <new>
#include <typeinfo>

#include <opencv2/core.hpp>

#include "visionpipe/error.hpp"

namespace visionpipe::core::internal {

namespace {

std::string demangle(const char* name) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> out(abi::__cxa_demangle(name, nullptr, nullptr, &status),
                                             std::free);
  return status == 0 && out ? std::string(out.get()) : std::string(name);
}

}  // namespace

CaughtError describe_current_exception() {
  try {
    throw;
  } catch (const Error& e) {
    return {e.what(), e.detail()};
  } catch (const cv::Exception& e) {
    // what() is OpenCV's multi-line banner (version, file, function, code); the user gets the
    // check that failed, the developer where it is.
    std::string message = e.code == cv::Error::StsAssert ? "check failed: " + e.err
                                                           : "OpenCV error " + std::to_string(e.code) + ": " + e.err;
    std::string detail = e.file + ":" + std::to_string(e.line);
    if (!e.func.empty()) detail += " in " + e.func;
    return {std::move(message), std::move(detail)};
  } catch (const std::bad_alloc& e) {
    return {"out of memory (" + demangle(typeid(e).name()) + ")", "exception of type " + demangle(typeid(e).name())};
  } catch (const std::exception& e) {
    return {e.what(), "exception of type " + demangle(typeid(e).name())};
  } catch (...) {
    return {"unknown exception (not derived from std::exception)", ""};
  }
}

}  // namespace visionpipe::core::internal
