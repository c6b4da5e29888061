// Shared helpers of the parser and validator tests.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_stages.hpp"
#include "visionpipe/core/diagnostic.hpp"
#include "visionpipe/core/pipeline.hpp"
#include "visionpipe/core/registry.hpp"
#include "visionpipe/core/validate.hpp"

namespace visionpipe::test {

inline std::filesystem::path data_dir() {
  return std::filesystem::path(VISIONPIPE_SOURCE_DIR) / "tests" / "core" / "pipeline" / "data";
}

inline const core::Diagnostic* find_diagnostic(const std::vector<core::Diagnostic>& diagnostics,
                                               const std::string& kind, const std::string& node_id = "*",
                                               const std::string& key = "*") {
  for (const auto& d : diagnostics)
    if (d.kind == kind && (node_id == "*" || d.node_id == node_id) && (key == "*" || d.key == key)) return &d;
  return nullptr;
}

inline size_t count_errors(const std::vector<core::Diagnostic>& diagnostics) {
  size_t n = 0;
  for (const auto& d : diagnostics) n += d.severity == core::Severity::kError;
  return n;
}

// A registry holding the test stages, and shortcuts to load + validate.
class PipelineTest : public ::testing::Test {
 protected:
  PipelineTest() { register_test_stages(registry_); }

  // The fixtures name input files that are not there (they are about structure): by default the
  // input-file check is off here; the tests of that check turn it on.
  static core::ValidateOptions without_file_checks() {
    core::ValidateOptions options;
    options.check_input_files = false;
    return options;
  }
  core::ValidationResult validate_file(const std::string& relative, const std::vector<std::string>& overrides = {},
                                       const core::ValidateOptions& options = without_file_checks()) {
    return core::validate_pipeline(core::load_pipeline(data_dir() / relative, overrides), registry_, options);
  }
  core::ValidationResult validate_text(const std::string& yaml, const std::vector<std::string>& overrides = {},
                                       const core::ValidateOptions& options = without_file_checks()) {
    return core::validate_pipeline(core::load_pipeline_string(yaml, data_dir() / "inline.yaml", overrides),
                                   registry_, options);
  }
  static const core::ResolvedNode& node(const core::ValidatedPipeline& p, const std::string& id) {
    for (const auto& n : p.nodes)
      if (n.id == id) return n;
    throw std::runtime_error("no node " + id);
  }

  core::Registry registry_;
};

}  // namespace visionpipe::test
