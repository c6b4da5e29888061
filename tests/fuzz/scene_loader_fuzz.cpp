// Fuzzes sim's scene loader: scene YAML text -> Scene, or a visionpipe::Error naming file:line.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "scene.hpp"
#include "visionpipe/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)visionpipe::sim::parse_scene(visionpipe::fuzz::as_text(data, size), "fuzz_scene.yaml");
  } catch (const visionpipe::Error&) {
  }
  return 0;
}
