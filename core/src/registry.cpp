// Plugin loading with Boost.DLL and the stage registry (see registry.hpp).
//
// A plugin is accepted or refused as a whole: register_stages() fills a staging Registrar, every
// stage and packet type it produced is checked (duplicates, unknown port types), and only then is
// anything committed. A half-registered plugin would leave the registry in a state no plugin author
// wrote, and the user could not tell which of its stages are missing.
#include "visionpipe/core/registry.hpp"
#include "visionpipe/core/metrics.hpp"

#include <dlfcn.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>

#include "stage_failure.hpp"
#include "visionpipe/geometry_types.hpp"
#include "visionpipe/types.hpp"

namespace visionpipe::core {

namespace fs = std::filesystem;
namespace dll = boost::dll;

namespace {

// rtld_now: every undefined symbol is resolved inside load_file(), so a plugin built against
//   another libvisionpipe/OpenCV fails here with the loader's message and the file, instead of
//   crashing at the first call of a missing function in the middle of a run.
// rtld_local: a plugin's symbols never satisfy another plugin's undefined ones, so two plugins
//   bundling different versions of one helper cannot interpose each other. Plugins only talk to
//   the core through the SDK's abstract classes and the entry symbol, which we look up on this
//   library's own handle, so nothing needs to be global.
#ifdef VISIONPIPE_SANITIZE
// Sanitizer builds only: RTLD_NODELETE keeps an unloaded plugin mapped until exit, so that
// LeakSanitizer, which runs at exit, can name the function of a plugin that leaked instead of
// printing "<unknown module>". Boost.DLL passes native dlopen flags through on POSIX.
constexpr dll::load_mode::type kPluginLoadMode = dll::load_mode::rtld_now | dll::load_mode::rtld_local |
                                                 static_cast<dll::load_mode::type>(RTLD_NODELETE);
#else
constexpr dll::load_mode::type kPluginLoadMode = dll::load_mode::rtld_now | dll::load_mode::rtld_local;
#endif

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

std::string describe_owner(const std::string& plugin_name, const fs::path& file) {
  if (file.empty()) return "'" + plugin_name + "'";
  return "plugin '" + plugin_name + "' (" + file.string() + ")";
}

// The loader's own reason, without the file name it repeats in front ("<file>: reason").
std::string loader_reason(const fs::path& file, const std::error_code& ec) {
  const char* text = ::dlerror();
  if (text == nullptr) return ec.message();
  std::string reason = text;
  const std::string prefix = file.string() + ": ";
  if (reason.rfind(prefix, 0) == 0) reason.erase(0, prefix.size());
  // The plugin itself exists (checked before), so this is one of the libraries it links.
  if (reason.find("cannot open shared object file") != std::string::npos)
    reason += " (a library the plugin depends on: is it installed, and on the loader's path?)";
  return reason;
}

std::string current_exception_message() {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}

// Collects what register_stages() adds, so that it can be checked before it is committed.
class StagingRegistrar final : public Registrar {
 public:
  void add_stage(StageInfo info) override { stages.push_back(std::move(info)); }
  void add_packet_type(PacketTypeInfo info) override { packet_types.push_back(std::move(info)); }

  std::vector<StageInfo> stages;
  std::vector<PacketTypeInfo> packet_types;
};

// Loads `file` and runs its registration in a child process; what the plugin registers does not
// matter there (the parent does it again and checks it), only whether the process survives.
// Returns why the plugin must be refused, or nothing when the child ended normally.
std::optional<std::string> crash_in_child(const fs::path& file) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return std::string("cannot start a process to try it in: ") + std::strerror(errno);
  if (pid == 0) {
    // Outside the try: the library must outlive the plugin's exception objects.
    dll::shared_library library;
    try {
      library.load(file, kPluginLoadMode);
      if (library.has(kPluginEntrySymbol)) {
        const PluginDescriptor* descriptor = library.get_alias<PluginEntryFn>(kPluginEntrySymbol)();
        if (descriptor != nullptr && descriptor->api_version == kApiVersion && descriptor->register_stages) {
          StagingRegistrar staging;
          descriptor->register_stages(staging);
        }
      }
    } catch (...) {
      // The parent reports exceptions and load failures with their messages.
    }
    std::fflush(nullptr);
    // Neither unload the plugin nor run the parent's exit handlers: a crash there is not the plugin's.
    ::_exit(0);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return std::string("lost the process it was tried in: ") + std::strerror(errno);
  }
  if (WIFSIGNALED(status))
    return "it crashed while loading or registering its stages (" + describe_signal(WTERMSIG(status)) +
           ", in a separate process); the plugin is refused";
  if (WEXITSTATUS(status) != 0)
    return "it ended the process while loading or registering its stages (exit status " +
           std::to_string(WEXITSTATUS(status)) + ", in a separate process); the plugin is refused";
  return std::nullopt;
}

fs::path canonical_or_absolute(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p) : c;
}

}  // namespace

struct Registry::Impl {
  // Declared before `stages` so that it is destroyed after them: a StageEntry's std::function
  // members are code of its plugin, and StageEntry itself releases its library before its info.
  std::vector<std::shared_ptr<dll::shared_library>> libraries;
  std::map<std::string, std::unique_ptr<StageEntry>, std::less<>> stages;
  std::map<std::string, std::string, std::less<>> aliases;  // deprecated stage name -> registry name
  std::vector<PluginRecord> plugins;
  std::vector<PluginLoadError> errors;
  std::vector<PacketTypeInfo> packet_types;
  std::set<fs::path> loaded_files;  // canonical paths
  bool probe_in_child = false;

  ~Impl() {
    stages.clear();
    libraries.clear();
  }

  void error(const fs::path& file, std::string message) {
    errors.push_back({file, std::move(message)});
  }

  const PacketTypeInfo* find_packet_type(std::string_view name) const {
    for (const auto& t : packet_types)
      if (t.name == name) return &t;
    return nullptr;
  }

  // Everything wrong with one batch of registrations (a plugin's, or one host stage), as messages
  // that still need the owner in front. `new_types` are the batch's own packet types, already
  // checked, which its ports may use.
  std::vector<std::string> check_stages(const std::vector<StageInfo>& batch,
                                        const std::vector<PacketTypeInfo>& new_types) const {
    std::vector<std::string> problems;
    auto known = [&](const std::string& type) {
      if (find_packet_type(type)) return true;
      return std::any_of(new_types.begin(), new_types.end(),
                         [&](const PacketTypeInfo& t) { return t.name == type; });
    };
    std::set<std::string> names_in_batch;
    std::set<std::string> all_batch_names;
    for (const StageInfo& s : batch) all_batch_names.insert(s.name);
    std::map<std::string, std::string> batch_aliases;  // deprecated name -> the stage declaring it
    for (const StageInfo& s : batch) {
      if (s.name.empty()) {
        problems.push_back("a stage has an empty name");
        continue;
      }
      if (!names_in_batch.insert(s.name).second)
        problems.push_back("stage '" + s.name + "' is registered twice");
      if (auto it = stages.find(s.name); it != stages.end()) {
        const StageEntry& other = *it->second;
        problems.push_back("stage '" + s.name + "' is already registered by " +
                           describe_owner(other.plugin_name, other.plugin_file));
      }
      if (auto it = aliases.find(s.name); it != aliases.end())
        problems.push_back("stage '" + s.name + "' is already a deprecated name of stage '" + it->second + "'");
      for (std::string& p : check_deprecated_names(s, all_batch_names, batch_aliases)) problems.push_back(std::move(p));
      if (!s.create) problems.push_back("stage '" + s.name + "' has no factory");
      if (!s.reconfigure)
        for (const ParamSpec& spec : s.contract.params)
          if (spec.reconfigurable)
            problems.push_back("stage '" + s.name + "' declares parameter '" + spec.name +
                               "' reconfigurable but defines no reconfigure(const OpenContext&, const Params&)");
      // A declaration that matches nothing (a malformed pattern) would make every run of the stage
      // fail on its metrics: refused here, where the plugin is named.
      for (const std::string& p : metric_spec_problems(s.contract.metrics))
        problems.push_back("stage '" + s.name + "' declares a bad metric: " + p);
      auto check_ports = [&](const std::vector<PortSpec>& ports, const char* direction) {
        std::set<std::string> port_names;
        for (const PortSpec& port : ports) {
          // A pipeline writes `node.port` and `node.port.k`: a dot or space in the name would be read as that.
          if (port.name.empty() || port.name.find_first_of(". \t") != std::string::npos)
            problems.push_back("stage '" + s.name + "' declares " + direction + " port '" + port.name +
                               "': a port name must be non-empty, without dots or spaces");
          if (!port_names.insert(port.name).second)
            problems.push_back("stage '" + s.name + "' declares " + direction + " port '" +
                               port.name + "' twice");
          if (!known(port.type))
            problems.push_back("stage '" + s.name + "' " + direction + " port '" + port.name +
                               "' has unknown packet type '" + port.type + "'");
          if (!port.type_param.empty()) {
            const auto param = std::find_if(s.contract.params.begin(), s.contract.params.end(),
                                            [&](const ParamSpec& p) { return p.name == port.type_param; });
            if (param == s.contract.params.end() || param->type != ParamType::kString)
              problems.push_back("stage '" + s.name + "' " + direction + " port '" + port.name +
                                 "' takes its type from parameter '" + port.type_param +
                                 "', which the stage does not declare as a string");
            if (port.type != kAnyPacketType)
              problems.push_back("stage '" + s.name + "' " + direction + " port '" + port.name +
                                 "' takes its type from a parameter but declares type '" + port.type + "' too");
          }
        }
      };
      check_ports(s.contract.inputs, "input");
      check_ports(s.contract.outputs, "output");
      for (const TopicSpec& topic : s.contract.topics) {
        const auto param = std::find_if(s.contract.params.begin(), s.contract.params.end(),
                                        [&](const ParamSpec& p) { return p.name == topic.name_param; });
        if (param == s.contract.params.end() || param->type != ParamType::kString)
          problems.push_back("stage '" + s.name + "' names its topic by parameter '" + topic.name_param +
                             "', which the stage does not declare as a string");
        const auto& ports = topic.role == TopicSpec::Role::kPublish ? s.contract.inputs : s.contract.outputs;
        if (std::none_of(ports.begin(), ports.end(), [&](const PortSpec& p) { return p.name == topic.port; }))
          problems.push_back("stage '" + s.name + "' carries its topic's packets on port '" + topic.port + "', which it " +
                             "does not declare as an " + (topic.role == TopicSpec::Role::kPublish ? "input" : "output"));
      }
    }
    return problems;
  }

  // A stage's deprecated names must not be anyone's name or another deprecated name, or a pipeline
  // naming one would mean two stages; the same for its parameters' deprecated names.
  std::vector<std::string> check_deprecated_names(const StageInfo& s, const std::set<std::string>& batch_names,
                                                  std::map<std::string, std::string>& batch_aliases) const {
    std::vector<std::string> problems;
    for (const std::string& old_name : s.deprecated_names) {
      const std::string claim = "stage '" + s.name + "' declares the deprecated name '" + old_name + "'";
      if (old_name.empty()) {
        problems.push_back("stage '" + s.name + "' declares an empty deprecated name");
      } else if (old_name == s.name) {
        problems.push_back(claim + ", which is its own name");
      } else if (auto it = stages.find(old_name); it != stages.end()) {
        problems.push_back(claim + ", which is the name of a stage registered by " +
                           describe_owner(it->second->plugin_name, it->second->plugin_file));
      } else if (batch_names.count(old_name)) {
        problems.push_back(claim + ", which is the name of another stage of the same plugin");
      } else if (auto known = aliases.find(old_name); known != aliases.end()) {
        problems.push_back(claim + ", which is already a deprecated name of stage '" + known->second + "'");
      } else if (auto [other, fresh] = batch_aliases.emplace(old_name, s.name); !fresh) {
        problems.push_back(claim + ", which stage '" + other->second + "' declares too");
      }
    }
    std::map<std::string, std::string> param_names;  // name or deprecated name -> parameter
    for (const ParamSpec& p : s.contract.params) param_names.emplace(p.name, p.name);
    for (const ParamSpec& p : s.contract.params) {
      for (const std::string& old_name : p.deprecated_aliases) {
        auto [other, fresh] = param_names.emplace(old_name, p.name);
        if (fresh) continue;
        problems.push_back("stage '" + s.name + "' parameter '" + p.name + "' declares the deprecated name '" +
                           old_name + "', which " +
                           (other->first == other->second ? "is the name of a parameter"
                                                          : "is a deprecated name of '" + other->second + "' too"));
      }
    }
    return problems;
  }

  void commit_aliases(const StageInfo& s) {
    for (const std::string& old_name : s.deprecated_names) aliases.emplace(old_name, s.name);
  }

  std::vector<std::string> check_packet_types(const std::vector<PacketTypeInfo>& batch) const {
    std::vector<std::string> problems;
    std::map<std::string, std::string> in_batch;
    for (const PacketTypeInfo& t : batch) {
      if (t.name.empty()) {
        problems.push_back("a packet type has an empty name");
        continue;
      }
      const PacketTypeInfo* existing = find_packet_type(t.name);
      auto [it, inserted] = in_batch.emplace(t.name, t.doc);
      const std::string* other_doc = existing ? &existing->doc : (inserted ? nullptr : &it->second);
      // The same type declared by two plugins (a shared header) is fine; two meanings are not.
      if (other_doc && *other_doc != t.doc)
        problems.push_back("packet type '" + t.name + "' (\"" + t.doc +
                           "\") is already known with another meaning (\"" + *other_doc + "\")");
    }
    return problems;
  }

  void commit_packet_types(const std::vector<PacketTypeInfo>& batch) {
    for (const PacketTypeInfo& t : batch)
      if (!find_packet_type(t.name)) packet_types.push_back(t);
  }
};

Registry::Registry() : impl_(std::make_unique<Impl>()) {
  impl_->packet_types = {
      packet_type_info<Image>(),
      packet_type_info<Disparity>(),
      packet_type_info<Detections>(),
      packet_type_info<Points3D>(),
      packet_type_info<RigidTransform>(),
      packet_type_info<ImuSample>(),
      packet_type_info<Metrics>(),
      packet_type_info<Scalar>(),
      packet_type_info<StereoGeometry>(),
      packet_type_info<Roi>(),
      {std::string(kAnyPacketType), "accepts a packet of any type (generic sinks)"},
  };
}

Registry::~Registry() = default;

void Registry::set_probe_in_child(bool on) { impl_->probe_in_child = on; }

void Registry::load_directory(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    impl_->error(dir, "plugin folder " + quoted(dir) + " does not exist");
    return;
  }
  if (!fs::is_directory(dir, ec)) {
    impl_->error(dir, "plugin folder " + quoted(dir) + " is not a folder");
    return;
  }
  std::vector<fs::path> files;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code entry_ec;
    if (it->path().extension() == ".so" && it->is_regular_file(entry_ec)) files.push_back(it->path());
  }
  if (ec) {
    impl_->error(dir, "cannot list plugin folder " + quoted(dir) + ": " + ec.message());
    return;
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) load_file(file);
}

void Registry::load_file(const fs::path& given) {
  std::error_code ec;
  if (!fs::exists(given, ec)) {
    impl_->error(given, "plugin file " + quoted(given) + " does not exist");
    return;
  }
  if (!fs::is_regular_file(given, ec)) {
    impl_->error(given, "plugin file " + quoted(given) + " is not a regular file");
    return;
  }
  const fs::path file = canonical_or_absolute(given);
  // The same file reached twice (two folders on the path, a symlink) is one plugin, loaded once.
  if (impl_->loaded_files.count(file)) return;

  auto fail = [&](const std::string& reason) {
    impl_->error(file, "cannot load plugin " + quoted(file) + ": " + reason);
  };

  if (impl_->probe_in_child) {
    if (std::optional<std::string> crash = crash_in_child(file)) {
      fail(*crash);
      return;
    }
  }

  // Order matters: `library` must outlive `staging` and any exception object of the plugin.
  auto library = std::make_shared<dll::shared_library>();
  library->load(file, ec, kPluginLoadMode);
  if (ec) {
    fail(loader_reason(file, ec));
    return;
  }
  if (!library->has(kPluginEntrySymbol)) {
    fail(std::string("not a visionpipe plugin: it does not export the entry symbol '") +
         kPluginEntrySymbol + "' (define it with VISIONPIPE_PLUGIN)");
    return;
  }
  const PluginDescriptor* descriptor = nullptr;
  try {
    descriptor = library->get_alias<PluginEntryFn>(kPluginEntrySymbol)();
  } catch (...) {
    fail("its entry function threw: " + current_exception_message());
    return;
  }
  if (descriptor == nullptr) {
    fail("its entry function returned no descriptor");
    return;
  }
  // Read before anything else: the rest of the descriptor's layout is only trusted when it matches.
  if (descriptor->api_version != kApiVersion) {
    std::ostringstream os;
    os << "built for SDK API " << descriptor->api_version << ", this visionpipe has API "
       << kApiVersion << "; rebuild the plugin against this visionpipe";
    fail(os.str());
    return;
  }
  if (descriptor->name == nullptr || *descriptor->name == '\0' || descriptor->register_stages == nullptr) {
    fail("its descriptor has no name or no register_stages function");
    return;
  }

  PluginRecord record;
  record.file = file;
  record.name = descriptor->name;
  record.version = descriptor->version ? descriptor->version : "";
  record.description = descriptor->description ? descriptor->description : "";
  record.api_version = descriptor->api_version;

  StagingRegistrar staging;
  try {
    descriptor->register_stages(staging);
  } catch (...) {
    // Caught here, while the library that threw is still loaded.
    impl_->error(file, "plugin '" + record.name + "' (" + file.string() +
                           ") failed while registering its stages: " + current_exception_message() +
                           "; the plugin is refused");
    return;
  }

  std::vector<std::string> problems = impl_->check_packet_types(staging.packet_types);
  for (std::string& p : impl_->check_stages(staging.stages, staging.packet_types))
    problems.push_back(std::move(p));
  if (!problems.empty()) {
    for (const std::string& p : problems)
      impl_->error(file, "plugin '" + record.name + "' (" + file.string() + "): " + p +
                             "; the whole plugin is refused");
    return;
  }

  impl_->commit_packet_types(staging.packet_types);
  for (const PacketTypeInfo& t : staging.packet_types) record.packet_types.push_back(t.name);
  for (StageInfo& info : staging.stages) {
    record.stages.push_back(info.name);
    auto entry = std::make_unique<StageEntry>();
    entry->plugin_name = record.name;
    entry->plugin_file = file;
    entry->library = library;
    entry->info = std::move(info);
    impl_->commit_aliases(entry->info);
    const std::string name = entry->info.name;
    impl_->stages.emplace(name, std::move(entry));
  }
  std::sort(record.stages.begin(), record.stages.end());
  impl_->libraries.push_back(std::move(library));
  impl_->loaded_files.insert(file);
  impl_->plugins.push_back(std::move(record));
}

void Registry::load_directories(const std::vector<fs::path>& dirs, bool missing_ok) {
  std::set<fs::path> seen;
  for (const fs::path& dir : dirs) {
    if (!seen.insert(canonical_or_absolute(dir)).second) continue;
    std::error_code ec;
    if (missing_ok && !fs::exists(dir, ec)) continue;
    load_directory(dir);
  }
}

void Registry::add_stage(StageInfo info, const std::string& plugin_name) {
  std::vector<StageInfo> batch;
  batch.push_back(std::move(info));
  const std::vector<std::string> problems = impl_->check_stages(batch, {});
  if (!problems.empty()) {
    for (const std::string& p : problems)
      impl_->error({}, "'" + plugin_name + "': " + p + "; the stage is refused");
    return;
  }
  auto entry = std::make_unique<StageEntry>();
  entry->plugin_name = plugin_name;
  entry->info = std::move(batch.front());
  impl_->commit_aliases(entry->info);
  const std::string name = entry->info.name;
  impl_->stages.emplace(name, std::move(entry));
}

const StageEntry* Registry::find_stage(std::string_view name) const {
  auto it = impl_->stages.find(name);
  if (it != impl_->stages.end()) return it->second.get();
  auto alias = impl_->aliases.find(name);
  return alias == impl_->aliases.end() ? nullptr : find_stage(alias->second);
}

std::vector<std::string> Registry::stage_names() const {
  std::vector<std::string> names;
  names.reserve(impl_->stages.size());
  for (const auto& [name, entry] : impl_->stages) names.push_back(name);
  return names;  // std::map keeps them sorted
}

const std::vector<PluginRecord>& Registry::plugins() const { return impl_->plugins; }

const std::vector<PluginLoadError>& Registry::errors() const { return impl_->errors; }

bool Registry::knows_packet_type(std::string_view name) const {
  return impl_->find_packet_type(name) != nullptr;
}

const PacketTypeInfo* Registry::packet_type(std::string_view name) const {
  return impl_->find_packet_type(name);
}

const std::vector<PacketTypeInfo>& Registry::packet_types() const { return impl_->packet_types; }

std::shared_ptr<Stage> Registry::create_stage(const StageEntry& entry, const ParamValues& params) const {
  const std::string& name = entry.info.name;
  if (!entry.info.create) VP_THROW("stage '" << name << "' has no factory");
  std::unique_ptr<Stage> stage;
  try {
    stage = entry.info.create(params);
  } catch (...) {
    // A fresh Error made here: the plugin's exception object (and its vtable) stays behind. The
    // caller names node, stage and plugin; the message is the stage's own, whatever it threw.
    internal::CaughtError caught = internal::describe_current_exception();
    throw Error(caught.message, caught.detail);
  }
  if (!stage) VP_THROW("stage '" << name << "' factory returned no stage");
  if (!entry.library) return std::shared_ptr<Stage>(std::move(stage));
  // The deleter owns a reference to the library: the stage's destructor is plugin code, so the
  // library must outlive it even when the registry is gone ("the library outlives what it made").
  return std::shared_ptr<Stage>(stage.release(), [library = entry.library](Stage* s) { delete s; });
}

std::string describe_signal(int signal_number) {
  const char* abbreviation = ::sigabbrev_np(signal_number);
  const char* description = ::strsignal(signal_number);
  std::string text = "signal ";
  text += abbreviation ? std::string("SIG") + abbreviation : std::to_string(signal_number);
  if (description) text += std::string(" (") + description + ")";
  return text;
}

std::vector<fs::path> default_plugin_dirs(const fs::path& executable) {
  std::vector<fs::path> dirs;
  std::set<fs::path> seen;
  auto add = [&](const fs::path& dir, bool only_if_present) {
    std::error_code ec;
    if (dir.empty()) return;
    if (only_if_present && !fs::is_directory(dir, ec)) return;
    const fs::path resolved = canonical_or_absolute(dir);
    if (seen.insert(resolved).second) dirs.push_back(resolved);
  };

  // A bare program name (argv[0] found through PATH) says nothing about where it lives.
  fs::path exe = executable;
  if (exe.empty() || !exe.has_parent_path()) {
    std::error_code ec;
    exe = dll::program_location(ec);
  }
  // The plugin folder relative to the prefix as configured (lib/visionpipe/plugins, or
  // lib/<multiarch>/visionpipe/plugins for a /usr prefix), so a tree moved elsewhere still finds it.
  if (!exe.empty())
    add(canonical_or_absolute(exe).parent_path() / ".." / VISIONPIPE_RELATIVE_PLUGIN_DIR, true);
#ifdef VISIONPIPE_INSTALL_PLUGIN_DIR
  add(VISIONPIPE_INSTALL_PLUGIN_DIR, true);
#endif
  // Folders the user named are kept even when absent, so that loading them reports the mistake.
  if (const char* env = std::getenv("VISIONPIPE_PLUGIN_PATH")) {
    std::string list = env;
    size_t start = 0;
    while (start <= list.size()) {
      const size_t end = std::min(list.find(':', start), list.size());
      add(list.substr(start, end - start), false);
      start = end + 1;
    }
  }
  return dirs;
}

}  // namespace visionpipe::core
