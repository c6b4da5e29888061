// `visionpipe graph P.yaml`: the pipeline as a Graphviz DOT graph, or rendered by `dot`.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <iostream>
#include <algorithm>
#include <functional>
#include <map>
#include <vector>
#include <sstream>

#include "cli.hpp"
#include "visionpipe/io.hpp"

extern char** environ;

namespace visionpipe::cli {

namespace fs = std::filesystem;

namespace {

// The inside of a DOT double-quoted string.
std::string escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

std::string quoted(const std::string& s) {
  std::string out(1, '"');
  out += escaped(s);
  out += '"';
  return out;
}

std::string to_dot(const core::ValidatedPipeline& pipeline) {
  std::ostringstream os;
  os << "digraph " << quoted(pipeline.name.empty() ? pipeline.file.stem().string() : pipeline.name)
     << " {\n";
  os << "  rankdir=LR;\n";
  os << "  node [shape=box, style=rounded, fontname=\"Helvetica\"];\n";
  os << "  edge [fontname=\"Helvetica\", fontsize=10];\n";
  // Subgraph instances ("pair0/match": instance pair0) are clusters, nested ones inside theirs.
  std::map<std::string, std::vector<size_t>> members;  // instance prefix ("" = top level) -> nodes
  std::map<std::string, std::vector<std::string>> children;
  for (size_t i = 0; i < pipeline.nodes.size(); ++i) {
    const std::string& id = pipeline.nodes[i].id;
    const size_t slash = id.rfind('/');
    const std::string prefix = slash == std::string::npos ? std::string() : id.substr(0, slash);
    members[prefix].push_back(i);
    for (std::string p = prefix; !p.empty();) {
      const size_t up = p.rfind('/');
      const std::string parent = up == std::string::npos ? std::string() : p.substr(0, up);
      auto& list = children[parent];
      if (std::find(list.begin(), list.end(), p) != list.end()) break;
      list.push_back(p);
      p = parent;
    }
  }
  const std::function<void(const std::string&, const std::string&)> emit = [&](const std::string& prefix,
                                                                               const std::string& indent) {
    for (size_t i : members[prefix]) {
      const auto& node = pipeline.nodes[i];
      const Contract& contract = node.stage->info.contract;
      // Sources point into the graph, sinks close it: the shapes tell them apart from filters.
      std::string shape;
      if (contract.is_source()) shape = ", shape=invhouse, style=\"\"";
      else if (contract.outputs.empty()) shape = ", shape=house, style=\"\"";
      // "\n" inside a DOT label is a line break; written as the two characters backslash and n.
      os << indent << quoted(node.id) << " [label=\"" << escaped(node.id) << "\\n"
         << escaped(node.stage->info.name) << "\"" << shape << "];\n";
    }
    for (const std::string& child : children[prefix]) {
      os << indent << "subgraph " << quoted("cluster_" + child) << " {\n"
         << indent << "  label=" << quoted(child) << "; style=dashed;\n";
      emit(child, indent + "  ");
      os << indent << "}\n";
    }
  };
  emit("", "  ");
  for (const auto& node : pipeline.nodes) {
    for (const auto& in : node.inputs) {
      // Matching other than exact is drawn on the edge, dashed: the edge does not trigger calls.
      const bool follows = !in.policy.triggers();
      std::string label = in.from_port;
      if (in.from_element) label += "." + std::to_string(*in.from_element);
      label += "->" + in.port;
      if (follows) label += " (" + policy_text(in.policy) + ")";
      os << "  " << quoted(pipeline.nodes[in.from_node].id) << " -> " << quoted(node.id) << " [label="
         << quoted(label) << (follows ? ", style=dashed" : "") << "];\n";
    }
  }
  os << "}\n";
  return os.str();
}

// Pipe `dot_text` through `dot -T<format> -o <file>`. Returns an error message, empty on success.
std::string render_with_dot(const std::string& dot_text, const std::string& format, const fs::path& file) {
  int to_dot_fds[2];
  if (::pipe(to_dot_fds) != 0) return std::string("cannot create a pipe: ") + std::strerror(errno);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, to_dot_fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, to_dot_fds[1]);
  const std::string type_arg = "-T" + format;
  const std::string file_arg = file.string();
  std::vector<char*> argv = {const_cast<char*>("dot"), const_cast<char*>(type_arg.c_str()),
                             const_cast<char*>("-o"), const_cast<char*>(file_arg.c_str()), nullptr};
  pid_t pid = 0;
  const int spawn_error = ::posix_spawnp(&pid, "dot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(to_dot_fds[0]);
  if (spawn_error != 0) {
    ::close(to_dot_fds[1]);
    if (spawn_error == ENOENT)
      return "Graphviz 'dot' is not installed (apt-get install graphviz); write DOT with -o FILE.dot instead";
    return std::string("cannot run 'dot': ") + std::strerror(spawn_error);
  }

  // dot exiting early must show as its exit status, not kill us with SIGPIPE.
  struct sigaction ignore {}, previous {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGPIPE, &ignore, &previous);
  size_t written = 0;
  while (written < dot_text.size()) {
    const ssize_t n = ::write(to_dot_fds[1], dot_text.data() + written, dot_text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    written += static_cast<size_t>(n);
  }
  ::close(to_dot_fds[1]);
  sigaction(SIGPIPE, &previous, nullptr);

  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return "'dot -" + type_arg.substr(1) + "' failed (its message is above)";
  return {};
}

}  // namespace

int cmd_graph(const GlobalOptions& global, const GraphCommand& cmd) {
  const auto registry = load_registry(global);
  // A drawing shows the structure: the input files need not be on this machine.
  const core::ValidationResult validation =
      validate_file(*registry, global.variables, cmd.pipeline, cmd.overrides, ".", /*check_input_files=*/false);
  std::cerr << core::format_diagnostics(validation.diagnostics);
  if (!validation.ok()) {
    std::cerr << cmd.pipeline.string() << ": invalid pipeline, no graph drawn\n";
    return kExitFailure;
  }
  const std::string dot_text = to_dot(validation.pipeline);
  if (!cmd.output) {
    std::cout << dot_text;
    return kExitOk;
  }

  const fs::path& file = *cmd.output;
  std::string extension = file.extension().string();
  if (!extension.empty()) extension.erase(0, 1);
  try {
    if (extension == "dot" || extension == "gv") {
      write_file_atomically(file, dot_text);
      return kExitOk;
    }
    // svg, png, pdf (the command line only lets these through): rendered beside the target, then
    // renamed, so a failing `dot` leaves no half-written file.
    std::error_code ec;
    if (file.has_parent_path()) fs::create_directories(file.parent_path(), ec);
    const fs::path temporary = temporary_path_for(file);
    const std::string error = render_with_dot(dot_text, extension, temporary);
    if (!error.empty()) {
      fs::remove(temporary, ec);
      std::cerr << "visionpipe: error: " << error << "\n";
      return kExitFailure;
    }
    commit_file(temporary, file);
  } catch (const std::exception& e) {
    std::cerr << "visionpipe: error: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace visionpipe::cli
