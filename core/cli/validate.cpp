// `visionpipe validate P.yaml [Q.yaml ...]`: every problem of a pipeline, found before anything
// opens. Several files are pipelines that run together (processes exchanging packets over
// topics): each is validated, then their topics are checked against each other.
#include <algorithm>
#include <iostream>

#include "cli.hpp"

namespace visionpipe::cli {

namespace {

struct Counts {
  long errors = 0, warnings = 0;
};

Counts count(const std::vector<core::Diagnostic>& diagnostics) {
  Counts c;
  c.errors = std::count_if(diagnostics.begin(), diagnostics.end(),
                           [](const auto& d) { return d.severity == core::Severity::kError; });
  c.warnings = static_cast<long>(diagnostics.size()) - c.errors;
  return c;
}

std::string plural(long n, const char* one, const char* many) { return std::to_string(n) + " " + (n == 1 ? one : many); }

nlohmann::json file_json(const std::filesystem::path& file, const core::ValidationResult& result) {
  const Counts c = count(result.diagnostics);
  return {{"file", file.string()},
          {"ok", result.ok()},
          {"nodes", result.ok() ? result.pipeline.nodes.size() : 0},
          {"errors", c.errors},
          {"warnings", c.warnings},
          // "diagnostics" lists the first core::kMaxListedDiagnostics of these
          {"variables", variables_to_json(result.variables)},
          {"diagnostics_total", result.diagnostics.size()},
          {"diagnostics", core::diagnostics_to_json(result.diagnostics)}};
}

void print_file(const std::filesystem::path& file, const core::ValidationResult& result) {
  const Counts c = count(result.diagnostics);
  std::cout << core::format_diagnostics(result.diagnostics);
  std::cout << format_variables(result.variables);
  const size_t nodes = result.ok() ? result.pipeline.nodes.size() : 0;
  std::cout << file.string() << ": ";
  if (result.ok())
    std::cout << "ok, " << plural(static_cast<long>(nodes), "node", "nodes");
  else
    std::cout << plural(c.errors, "error", "errors");
  if (c.warnings > 0) std::cout << ", " << plural(c.warnings, "warning", "warnings");
  std::cout << "\n";
}

}  // namespace

int cmd_validate(const GlobalOptions& global, const ValidateCommand& cmd) {
  const auto registry = load_registry(global);
  std::vector<std::filesystem::path> files = {cmd.pipeline};
  files.insert(files.end(), cmd.more_pipelines.begin(), cmd.more_pipelines.end());
  std::vector<core::ValidationResult> results;
  for (const auto& file : files) results.push_back(validate_file(*registry, global.variables, file, cmd.overrides, ".", cmd.check_input_files));
  const bool each_ok = std::all_of(results.begin(), results.end(), [](const auto& r) { return r.ok(); });

  if (files.size() == 1) {
    if (cmd.format == Format::kJson)
      std::cout << file_json(files[0], results[0]).dump(2) << "\n";
    else
      print_file(files[0], results[0]);
    return each_ok ? kExitOk : kExitFailure;
  }

  // Together: the topics, once every file is valid on its own (an invalid one has no resolved types).
  std::vector<core::Diagnostic> topics;
  if (each_ok) {
    std::vector<core::ValidatedPipeline> pipelines;
    for (const auto& r : results) pipelines.push_back(r.pipeline);
    topics = core::check_topics(pipelines);
  }
  const bool ok = each_ok && !core::has_errors(topics);
  if (cmd.format == Format::kJson) {
    nlohmann::json out = {{"ok", ok}, {"pipelines", nlohmann::json::array()}};
    for (size_t i = 0; i < files.size(); ++i) out["pipelines"].push_back(file_json(files[i], results[i]));
    out["topics"] = core::diagnostics_to_json(topics);
    std::cout << out.dump(2) << "\n";
  } else {
    for (size_t i = 0; i < files.size(); ++i) print_file(files[i], results[i]);
    std::cout << core::format_diagnostics(topics);
    const Counts c = count(topics);
    std::cout << files.size() << " pipelines together: ";
    if (!each_ok)
      std::cout << "not all valid, topics not checked\n";
    else if (ok)
      std::cout << "ok, topics agree" << (c.warnings > 0 ? ", " + plural(c.warnings, "warning", "warnings") : "") << "\n";
    else
      std::cout << plural(c.errors, "topic error", "topic errors") << "\n";
  }
  return ok ? kExitOk : kExitFailure;
}

}  // namespace visionpipe::cli
