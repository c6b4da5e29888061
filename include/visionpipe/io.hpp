// visionpipe SDK: helpers for stages that write files.
//
// A run that fails or is interrupted must leave complete files or none: write to a temporary file
// beside the target and rename it into place (rename is atomic on POSIX within one file system).
#pragma once

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include "visionpipe/error.hpp"

namespace visionpipe {

// Temporary name beside `target`, unique per process.
inline std::filesystem::path temporary_path_for(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  // Built with += : the one-expression concatenation trips GCC 12's false -Wrestrict warning.
  std::string name = ".";
  name += target.filename().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  name += '-';
  name += std::to_string(counter++);
  return target.parent_path() / name;
}

// A failed write is about the target the user named; the temporary file beside it is only the
// how, so it goes into the error's detail.
[[noreturn]] inline void throw_write_error(const std::filesystem::path& target, const std::string& reason,
                                           const std::filesystem::path& temporary, const char* file, int line) {
  throw Error("cannot write '" + target.string() + "': " + reason,
              "temporary file '" + temporary.string() + "'; " + detail::source_location(file, line));
}

// Move a finished temporary file into place; removes the temporary on failure.
inline void commit_file(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) {
    const std::string reason = ec.message();
    std::filesystem::remove(temporary, ec);
    throw_write_error(target, reason, temporary, __FILE__, __LINE__);
  }
}

// Write `contents` to `path` atomically, creating parent folders.
inline void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) VP_THROW("cannot create folder '" << path.parent_path().string() << "': " << ec.message());
  const auto tmp = temporary_path_for(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      const int error = errno;
      throw_write_error(path, "cannot create a file in its folder (" + std::generic_category().message(error) + ")",
                        tmp, __FILE__, __LINE__);
    }
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(tmp, ec);
      throw_write_error(path, "writing failed (disk full?)", tmp, __FILE__, __LINE__);
    }
  }
  commit_file(tmp, path);
}

// --- text of table files (CSV) --------------------------------------------------------------------

// Shortest text that reads back as the same double ("0.1", not "0.10000000000000001"); "nan",
// "inf", "-inf" for the non-finite values.
inline std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

// RFC 4180: quote a field holding a comma, quote or line break; double the quotes inside.
inline std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// --- output paths ---------------------------------------------------------------------------------

// Whether two paths name the same file (compared after weakly_canonical; neither needs to exist).
inline bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  return std::filesystem::weakly_canonical(a, ec) == std::filesystem::weakly_canonical(b, ec);
}

// The run writes its own reports, metrics.json and timing.json, into the output folder at the end:
// a stage writing a file there under one of those names would lose it, so refuse it at open().
inline void refuse_run_report_path(const std::string& path, const std::filesystem::path& output_dir) {
  for (const char* reserved : {"metrics.json", "timing.json"}) {
    if (same_file(path, output_dir / reserved))
      VP_THROW("path '" << path << "' is the run's own " << reserved << "; choose another name");
  }
}

}  // namespace visionpipe
