// `visionpipe launch GROUP.yaml`: several pipelines, one process each (`visionpipe run`), like
// ros2 launch. Every pipeline of the group is validated, and the topics between them checked
// (core::check_topics), before any process starts; then each runs in its own process group with
// its output in DIR/<name>/, its output lines prefixed `[name] ` (stdout to stdout, stderr to
// stderr; launch's own lines, `[launch] ...`, on stderr). Ctrl-C or SIGTERM stops every
// pipeline (SIGTERM to each: they finish their frames in flight and write their files). A
// pipeline that fails or dies is reported with its status, and the others go on. The exit status
// is the worst of the pipelines' (0 < 1 < 130 < 128 + a signal that killed one).
//
// The group file:
//   group: loopback                       # a name (optional)
//   description: ...                      # (optional)
//   environment: {CYCLONEDDS_URI: "file://$GROUP_DIR/x.xml"}  # for every pipeline; $GROUP_DIR is
//                                          # the group file's folder
//   pipelines:
//     - name: publisher                   # unique, letters, digits, '_' and '-'
//       pipeline: publisher.yaml          # relative to the group file
//       set: {scene.count: 20}            # --set node.key=value (optional)
//       frames: 100                       # --frames (optional); also threads, realtime, live
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>
#include <map>
#include <set>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "cli.hpp"

namespace visionpipe::cli {

namespace fs = std::filesystem;

namespace {

struct GroupEntry {
  std::string name;
  fs::path pipeline;
  std::vector<std::string> overrides;   // node.key=value
  std::vector<std::string> run_options;  // --frames N, --threads N, --realtime, --live
  core::SourceLoc loc;
};

struct Group {
  std::string name;
  std::vector<std::pair<std::string, std::string>> environment;
  std::vector<GroupEntry> pipelines;
};

class GroupParser {
 public:
  explicit GroupParser(fs::path file) : file_(std::move(file)) {}

  std::optional<Group> parse() {
    YAML::Node root;
    try {
      root = YAML::LoadFile(file_.string());
    } catch (const YAML::BadFile&) {
      error({}, "", "cannot read the group file '" + file_.string() + "'");
      return std::nullopt;
    } catch (const YAML::Exception& e) {
      error(e.mark, "", "invalid YAML: " + e.msg);
      return std::nullopt;
    }
    if (!root.IsMap()) {
      error(root.Mark(), "", "a group file is a mapping with 'pipelines:' (a list of {name, pipeline})");
      return std::nullopt;
    }
    try {
      return parse_root(root);
    } catch (const YAML::Exception& e) {  // e.g. a key that is not a plain value
      error(e.mark, "", "cannot read the group file: " + e.msg);
      return std::nullopt;
    }
  }

  const std::vector<core::Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::optional<Group> parse_root(const YAML::Node& root) {
    Group group;
    static const std::vector<std::string> kKeys = {"group", "description", "environment", "pipelines"};
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end())
        unknown_key(kv.first, key, kKeys, "the group");
    }
    if (root["group"]) group.name = scalar(root["group"], "group");
    if (const YAML::Node env = root["environment"]) {
      if (!env.IsMap()) {
        error(env.Mark(), "environment", "'environment' must map variable names to values");
      } else {
        const std::string dir = fs::absolute(file_).parent_path().lexically_normal().string();
        for (const auto& kv : env) {
          std::string value = scalar(kv.second, "environment");
          for (size_t at; (at = value.find("$GROUP_DIR")) != std::string::npos;) value.replace(at, 10, dir);
          group.environment.emplace_back(kv.first.as<std::string>(), value);
        }
      }
    }
    const YAML::Node list = root["pipelines"];
    if (!list) {
      error(root.Mark(), "pipelines", "the group has no 'pipelines:' (a list of {name, pipeline})");
    } else if (!list.IsSequence() || list.size() == 0) {
      error(list.Mark(), "pipelines", "'pipelines' must be a non-empty list of {name, pipeline}");
    } else {
      for (const YAML::Node& item : list) entry(item, group);
    }
    if (!diagnostics_.empty()) return std::nullopt;
    return group;
  }

  void entry(const YAML::Node& item, Group& group) {
    if (!item.IsMap()) {
      error(item.Mark(), "pipelines", "each entry of 'pipelines' is a mapping {name, pipeline}");
      return;
    }
    static const std::vector<std::string> kKeys = {"name", "pipeline", "set", "frames", "threads", "realtime", "live"};
    for (const auto& kv : item) {
      const std::string key = kv.first.as<std::string>();
      if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end()) unknown_key(kv.first, key, kKeys, "a pipeline entry");
    }
    GroupEntry e;
    e.loc = loc(item.Mark());
    if (!item["name"]) {
      error(item.Mark(), "name", "the entry has no 'name' (its log prefix and output folder)");
    } else {
      e.name = scalar(item["name"], "name");
      const bool good = !e.name.empty() && std::all_of(e.name.begin(), e.name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
      });
      if (!good) error(item["name"].Mark(), "name", "name '" + e.name + "' must be letters, digits, '_' and '-'");
      for (const GroupEntry& other : group.pipelines)
        if (other.name == e.name)
          error(item["name"].Mark(), "name", "name '" + e.name + "' is used twice (first at " + other.loc.str() + ")");
    }
    if (!item["pipeline"]) {
      error(item.Mark(), "pipeline", "the entry has no 'pipeline' (a pipeline YAML file)");
    } else {
      const std::string written = scalar(item["pipeline"], "pipeline");
      e.pipeline = (fs::absolute(file_).parent_path() / written).lexically_normal();
      std::error_code ec;
      if (!written.empty() && !fs::is_regular_file(e.pipeline, ec))
        error(item["pipeline"].Mark(), "pipeline", "pipeline file '" + e.pipeline.string() + "' does not exist");
    }
    if (const YAML::Node set = item["set"]) {
      if (!set.IsMap()) {
        error(set.Mark(), "set", "'set' maps node.key to a value ({scene.count: 20})");
      } else {
        for (const auto& kv : set) {
          YAML::Emitter value;
          value << YAML::Flow << kv.second;
          e.overrides.push_back(kv.first.as<std::string>() + "=" + value.c_str());
        }
      }
    }
    for (const char* key : {"frames", "threads"})
      if (const YAML::Node n = item[key]) {
        const std::string text = scalar(n, key);
        const bool digits = !text.empty() && std::all_of(text.begin(), text.end(), ::isdigit);
        if (!digits) {
          error(n.Mark(), key, std::string("'") + key + "' must be a whole number, got '" + text + "'");
          continue;
        }
        e.run_options.insert(e.run_options.end(), {std::string("--") + key, text});
      }
    for (const char* key : {"realtime", "live"})
      if (const YAML::Node n = item[key]) {
        bool on = false;
        if (!YAML::convert<bool>::decode(n, on))
          error(n.Mark(), key, std::string("'") + key + "' must be true or false");
        else if (on)
          e.run_options.push_back(std::string("--") + key);
      }
    group.pipelines.push_back(std::move(e));
  }

  std::string scalar(const YAML::Node& n, const std::string& key) {
    if (!n.IsScalar()) {
      error(n.Mark(), key, "'" + key + "' must be a single value");
      return {};
    }
    return n.Scalar();
  }

  void unknown_key(const YAML::Node& key_node, const std::string& key, const std::vector<std::string>& keys,
                   const std::string& where) {
    error(key_node.Mark(), key,
          core::with_suggestion("unknown key '" + key + "' in " + where + " (keys: " + core::join_names(keys) + ")",
                                core::nearest_name(key, keys)));
  }

  core::SourceLoc loc(const YAML::Mark& mark) const {
    if (mark.is_null()) return {file_.string(), 0, 0};
    return {file_.string(), mark.line + 1, mark.column + 1};
  }

  void error(const YAML::Mark& mark, const std::string& key, const std::string& message) {
    core::Diagnostic d;
    d.kind = core::kind::kBadStructure;
    d.loc = loc(mark);
    d.key = key;
    d.message = message;
    diagnostics_.push_back(std::move(d));
  }

  fs::path file_;
  std::vector<core::Diagnostic> diagnostics_;
};

// One running pipeline: its process (group) and the two pipes its output comes through.
struct Child {
  const GroupEntry* entry = nullptr;
  pid_t pid = -1;
  std::array<int, 2> fds{-1, -1};           // stdout, stderr read ends (-1: closed)
  std::array<std::string, 2> partial;        // an unfinished line per stream
  std::optional<int> status;                 // exit status in launch's terms, once it ended
};

// Writes each whole line of `chunk` prefixed; keeps an unfinished last line in `partial`.
void write_prefixed(std::ostream& out, const std::string& name, std::string& partial, std::string_view chunk) {
  partial.append(chunk);
  size_t start = 0;
  for (size_t nl; (nl = partial.find('\n', start)) != std::string::npos; start = nl + 1)
    out << '[' << name << "] " << std::string_view(partial).substr(start, nl - start + 1);
  partial.erase(0, start);
  out.flush();
}

std::string signal_name(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  return abbrev ? std::string("SIG") + abbrev : "signal " + std::to_string(sig);
}

// Starts `visionpipe run` for one entry. The child gets its own process group, so that a Ctrl-C
// in the terminal reaches launch only, which passes one SIGTERM on.
Child start(const GlobalOptions& global, const Group& group, const GroupEntry& e, const fs::path& output_dir) {
  std::vector<std::string> args = {global.executable.string()};
  for (const fs::path& p : global.plugin_paths) args.insert(args.end(), {"--plugin-path", p.string()});
  if (global.verbose) args.push_back("--verbose");
  for (const auto& [name, value] : global.variables) args.insert(args.end(), {"--var", name + "=" + value});
  args.insert(args.end(), {"run", e.pipeline.string(), "--output", (output_dir / e.name).string()});
  for (const std::string& o : e.overrides) args.insert(args.end(), {"--set", o});
  args.insert(args.end(), e.run_options.begin(), e.run_options.end());

  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0)
    VP_THROW("launch: cannot create a pipe for '" << e.name << "': " << std::strerror(errno));
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) VP_THROW("launch: cannot start '" << e.name << "': " << std::strerror(errno));
  if (pid == 0) {
    ::setpgid(0, 0);
    ::dup2(out_pipe[1], STDOUT_FILENO);
    ::dup2(err_pipe[1], STDERR_FILENO);
    for (const auto& [name, value] : group.environment) ::setenv(name.c_str(), value.c_str(), 1);
    ::execv(argv[0], argv.data());
    const std::string message = "launch: cannot run " + args[0] + ": " + std::strerror(errno) + "\n";
    [[maybe_unused]] ssize_t n = ::write(STDERR_FILENO, message.data(), message.size());
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here: whichever runs first, the group exists before a signal is sent
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  Child c;
  c.entry = &e;
  c.pid = pid;
  c.fds = {out_pipe[0], err_pipe[0]};
  std::cerr << "[launch] " << e.name << ": pid " << pid << ", visionpipe run " << e.pipeline.string() << "\n"
            << std::flush;
  return c;
}

// Exit status in launch's terms, and a line saying how the pipeline ended.
int ended(Child& c, int wait_status) {
  int status = kExitFailure;
  std::string how;
  if (WIFEXITED(wait_status)) {
    status = WEXITSTATUS(wait_status);
    how = status == kExitOk ? "finished" : status == kExitInterrupted ? "stopped (status 130)"
                                                                      : "failed (status " + std::to_string(status) + ")";
  } else if (WIFSIGNALED(wait_status)) {
    status = 128 + WTERMSIG(wait_status);
    how = "was killed by " + signal_name(WTERMSIG(wait_status)) + " (status " + std::to_string(status) + ")";
  }
  c.status = status;
  std::cerr << "[launch] " << c.entry->name << " (pid " << c.pid << ") " << how << "\n" << std::flush;
  return status;
}

// Reads what the children write until every one has ended; SIGTERM to all on a stop request.
void supervise(std::vector<Child>& children, const StopOnSignal& stop) {
  bool stopping = false;
  while (true) {
    if (stop.requested() && !stopping) {
      stopping = true;
      std::cerr << "[launch] stopping every pipeline (SIGTERM)\n" << std::flush;
      for (const Child& c : children)
        if (!c.status) ::kill(-c.pid, SIGTERM);
    }
    std::vector<pollfd> fds;
    std::vector<std::pair<size_t, size_t>> owners;  // child, stream
    for (size_t i = 0; i < children.size(); ++i)
      for (size_t s = 0; s < 2; ++s)
        if (children[i].fds[s] >= 0) {
          fds.push_back({children[i].fds[s], POLLIN, 0});
          owners.emplace_back(i, s);
        }
    if (!fds.empty() && ::poll(fds.data(), fds.size(), 100) > 0) {
      for (size_t k = 0; k < fds.size(); ++k) {
        if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        Child& c = children[owners[k].first];
        const size_t s = owners[k].second;
        char buffer[4096];
        const ssize_t n = ::read(c.fds[s], buffer, sizeof buffer);
        std::ostream& out = s == 0 ? std::cout : std::cerr;
        if (n > 0) {
          write_prefixed(out, c.entry->name, c.partial[s], std::string_view(buffer, static_cast<size_t>(n)));
        } else if (n == 0 || errno != EINTR) {
          if (!c.partial[s].empty()) write_prefixed(out, c.entry->name, c.partial[s], "\n");
          ::close(c.fds[s]);
          c.fds[s] = -1;
        }
      }
    } else if (fds.empty()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    bool all_ended = true;
    for (Child& c : children) {
      if (c.status) continue;
      int wait_status = 0;
      // Reaped once its output is drained, so that its last lines come before the verdict.
      if (c.fds[0] < 0 && c.fds[1] < 0 && ::waitpid(c.pid, &wait_status, 0) == c.pid) {
        ended(c, wait_status);
        continue;
      }
      all_ended = false;
    }
    if (all_ended) return;
  }
}

}  // namespace

int cmd_launch(const GlobalOptions& global, const LaunchCommand& cmd) {
  GroupParser parser(cmd.group);
  const std::optional<Group> group = parser.parse();
  if (!group) {
    std::cout << core::format_diagnostics(parser.diagnostics());
    std::cout << cmd.group.string() << ": not launched\n";
    return kExitFailure;
  }
  // Everything is checked before anything starts: each pipeline, then the topics between them.
  const auto registry = load_registry(global);
  std::vector<core::ValidatedPipeline> validated;
  bool ok = true;
  for (const GroupEntry& e : group->pipelines) {
    const fs::path output = cmd.output_dir / e.name;
    core::ValidationResult result = validate_file(*registry, global.variables, e.pipeline, e.overrides, output, true);
    std::cout << core::format_diagnostics(result.diagnostics);
    if (!result.ok()) {
      std::cout << "[launch] " << e.name << ": " << e.pipeline.string() << " is not valid\n";
      ok = false;
    } else {
      validated.push_back(std::move(result.pipeline));
    }
  }
  if (ok) {
    const std::vector<core::Diagnostic> topics = core::check_topics(validated);
    std::cout << core::format_diagnostics(topics);
    ok = !core::has_errors(topics);
  }
  if (!ok) {
    std::cout << cmd.group.string() << ": not launched\n";
    return kExitFailure;
  }

  StopOnSignal stop;
  std::vector<Child> children;
  children.reserve(group->pipelines.size());
  try {
    for (const GroupEntry& e : group->pipelines) children.push_back(start(global, *group, e, cmd.output_dir));
  } catch (const Error& e) {
    std::cerr << e.what() << "\n";
    for (const Child& c : children) ::kill(-c.pid, SIGTERM);
    supervise(children, stop);
    return kExitFailure;
  }
  supervise(children, stop);
  int worst = kExitOk;
  for (const Child& c : children) worst = std::max(worst, c.status.value_or(kExitFailure));
  std::cout << "[launch] " << (group->name.empty() ? cmd.group.string() : group->name) << ": "
            << children.size() << " pipelines, exit status " << worst << "\n";
  return worst;
}

}  // namespace visionpipe::cli
