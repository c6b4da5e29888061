// visionpipe SDK: helpers for stages that write files.
//
// A run that fails or is interrupted must leave complete files or none: write to a temporary file
// beside the target and rename it into place (rename is atomic on POSIX within one file system).
#pragma once

#include <unistd.h>

#include <atomic>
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

// Move a finished temporary file into place; removes the temporary on failure.
inline void commit_file(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) {
    std::filesystem::remove(temporary, ec);
    VP_THROW("cannot write '" << target.string() << "': " << ec.message());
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
    if (!out) VP_THROW("cannot open '" << tmp.string() << "' for writing");
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(tmp, ec);
      VP_THROW("cannot write '" << path.string() << "' (disk full?)");
    }
  }
  commit_file(tmp, path);
}

}  // namespace visionpipe
