// Fuzzes the pipeline loader (core): YAML text -> PipelineDoc + diagnostics. A bad file must give
// diagnostics (or a visionpipe::Error); anything else escaping, a crash, a hang or a sanitizer
// report is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "visionpipe/core/pipeline.hpp"
#include "visionpipe/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)visionpipe::core::load_pipeline_string(visionpipe::fuzz::as_text(data, size), "fuzz.yaml");
  } catch (const visionpipe::Error&) {
  }
  return 0;
}
