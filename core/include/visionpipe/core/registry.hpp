// visionpipe core: plugin loading (Boost.DLL) and the stage registry.
//
// Every regular file ending in ".so" in a plugin folder is loaded as a plugin; anything that fails
// (not a shared library, no entry symbol, API version mismatch, a stage name or deprecated name
// another stage already uses, a missing dependency library) is recorded as a PluginLoadError with the file and the
// loader's reason — never skipped silently. A library stays loaded as long as any stage it created,
// or the registry, lives. With set_probe_in_child(true), a plugin that crashes while it is loaded
// or registers its stages (a segfault, an abort) is a load error too, instead of the end of the
// process.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "visionpipe/plugin.hpp"

namespace boost::dll {
class shared_library;
}

namespace visionpipe::core {

struct PluginRecord {
  std::filesystem::path file;
  std::string name;
  std::string version;
  std::string description;
  int api_version = 0;
  std::vector<std::string> stages;
  std::vector<std::string> packet_types;
};

struct PluginLoadError {
  std::filesystem::path file;
  std::string message;  // includes the file and the reason
};

struct StageEntry {
  // First member, so destroyed last: `info` holds code (factory, checks) that lives in the library.
  std::shared_ptr<boost::dll::shared_library> library;
  StageInfo info;
  std::string plugin_name;       // "" for built-ins
  std::filesystem::path plugin_file;
};

class Registry {
 public:
  Registry();  // knows the SDK's packet types ("image", "disparity", ...) and "any"
  ~Registry();
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  // Crash isolation for the scan, as GStreamer's gst-plugin-scanner: each plugin is first loaded
  // and registered in a child process; one that dies there (a signal) or ends the process is
  // refused with its path and the signal, and never loaded here. The child is a fork() without
  // exec: turn this on only while the process is single-threaded (the CLI does, at start-up).
  void set_probe_in_child(bool on);
  // Loads every *.so in `dir` (not recursive), sorted by name. A missing folder is an error.
  void load_directory(const std::filesystem::path& dir);
  void load_file(const std::filesystem::path& file);
  // Folders in order, skipping duplicates; folders that do not exist are skipped only when
  // `missing_ok` (the defaults: build and install folders), else an error.
  void load_directories(const std::vector<std::filesystem::path>& dirs, bool missing_ok);
  // Register a stage from the host program (tests, embedding). A duplicate name is an error
  // (recorded like a plugin's duplicate, with plugin_name in the message).
  void add_stage(StageInfo info, const std::string& plugin_name = "<host>");

  // By registry name or by a deprecated name (StageInfo::deprecated_names); the entry's info.name
  // is the registry name, so a caller can tell which it was given.
  const StageEntry* find_stage(std::string_view name) const;
  std::vector<std::string> stage_names() const;  // sorted
  const std::vector<PluginRecord>& plugins() const;
  const std::vector<PluginLoadError>& errors() const;
  bool knows_packet_type(std::string_view name) const;
  const PacketTypeInfo* packet_type(std::string_view name) const;  // nullptr when unknown
  const std::vector<PacketTypeInfo>& packet_types() const;

  // A stage instance that keeps its plugin library loaded until it is destroyed.
  std::shared_ptr<Stage> create_stage(const StageEntry& entry, const ParamValues& params) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The folders searched by default, in order: the plugin folder beside the executable
// (<exe>/../lib/visionpipe/plugins, which is both the build and the install layout), the install
// prefix's lib/visionpipe/plugins, then each entry of VISIONPIPE_PLUGIN_PATH (':'-separated).
// Canonical and deduplicated. The first two are left out when absent; VISIONPIPE_PLUGIN_PATH
// entries are kept even when absent, so load_directories(dirs, /*missing_ok=*/false) reports a
// mistyped entry. An empty `executable` (or a bare name from argv[0]) means this process.
std::vector<std::filesystem::path> default_plugin_dirs(const std::filesystem::path& executable);

// "signal SIGSEGV (Segmentation fault)": how a process that a crash ended is described (the plugin
// scan's child, compare's runs).
std::string describe_signal(int signal_number);

}  // namespace visionpipe::core
