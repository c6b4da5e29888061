// Fuzzes both PFM readers (sim's dataset reader and the header-only one eval.disparity uses): a
// file -> a CV_32FC1 map, or a visionpipe::Error naming the file.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "pfm.hpp"
#include "plugins/stereo/pfm.hpp"  // by path: both readers are called pfm.hpp
#include "visionpipe/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static visionpipe::fuzz::ScratchFile scratch("map.pfm");
  const auto& file = scratch.write(data, size);
  try {
    (void)visionpipe::sim::read_pfm(file);
  } catch (const visionpipe::Error&) {
  }
  try {
    (void)visionpipe::stereo::pfm::read(file);
  } catch (const visionpipe::Error&) {
  }
  return 0;
}
