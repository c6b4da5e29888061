// Fuzzes the one PFM reader (visionpipe/common/pfm.hpp; eval.disparity's ground truth and sim's
// datasets both go through it): a file -> a CV_32FC1 map, or a visionpipe::Error naming the file.
#include <cstddef>
#include <cstdint>

#include <visionpipe/common/pfm.hpp>

#include "fuzz_input.hpp"
#include "visionpipe/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static visionpipe::fuzz::ScratchFile scratch("map.pfm");
  const auto& file = scratch.write(data, size);
  try {
    (void)visionpipe::common::read_pfm(file);
  } catch (const visionpipe::Error&) {
  }
  return 0;
}
