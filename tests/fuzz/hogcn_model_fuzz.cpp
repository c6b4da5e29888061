// Fuzzes the HOG+CN model reader: a model file (JSON) -> LinearModel, or a visionpipe::Error
// naming the file and the key.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "model.hpp"
#include "visionpipe/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static visionpipe::fuzz::ScratchFile scratch("model.json");
  const auto& file = scratch.write(data, size);
  try {
    (void)visionpipe::hogcn::LinearModel::load(file);
  } catch (const visionpipe::Error&) {
  }
  return 0;
}
