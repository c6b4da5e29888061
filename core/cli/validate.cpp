// `visionpipe validate P.yaml`: every problem of a pipeline, found before anything opens.
#include <algorithm>
#include <iostream>

#include "cli.hpp"

namespace visionpipe::cli {

int cmd_validate(const GlobalOptions& global, const ValidateCommand& cmd) {
  const auto registry = load_registry(global);
  const core::ValidationResult result = validate_file(*registry, cmd.pipeline, cmd.overrides, ".", cmd.check_input_files);
  const auto errors = std::count_if(result.diagnostics.begin(), result.diagnostics.end(),
                                    [](const auto& d) { return d.severity == core::Severity::kError; });
  const auto warnings = static_cast<long>(result.diagnostics.size()) - errors;
  const size_t nodes = result.ok() ? result.pipeline.nodes.size() : 0;

  if (cmd.format == Format::kJson) {
    nlohmann::json out = {{"file", cmd.pipeline.string()},
                          {"ok", result.ok()},
                          {"nodes", nodes},
                          {"errors", errors},
                          {"warnings", warnings},
                          // "diagnostics" lists the first core::kMaxListedDiagnostics of these
                          {"diagnostics_total", result.diagnostics.size()},
                          {"diagnostics", core::diagnostics_to_json(result.diagnostics)}};
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << core::format_diagnostics(result.diagnostics);
    if (result.ok()) {
      std::cout << cmd.pipeline.string() << ": ok, " << nodes << (nodes == 1 ? " node" : " nodes");
      if (warnings > 0) std::cout << ", " << warnings << (warnings == 1 ? " warning" : " warnings");
      std::cout << "\n";
    } else {
      std::cout << cmd.pipeline.string() << ": " << errors << (errors == 1 ? " error" : " errors");
      if (warnings > 0) std::cout << ", " << warnings << (warnings == 1 ? " warning" : " warnings");
      std::cout << "\n";
    }
  }
  return result.ok() ? kExitOk : kExitFailure;
}

}  // namespace visionpipe::cli
