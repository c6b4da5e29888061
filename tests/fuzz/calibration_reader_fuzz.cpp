// Fuzzes the stereo calibration file reader (ours, OpenCV's, ROS camera_info, Kalibr, EuRoC): a file -> a calibration,
// or a visionpipe::Error naming the file and the key.
#include <cstddef>
#include <cstdint>

#include <visionpipe/common/calibration_file.hpp>
#include "fuzz_input.hpp"
#include "visionpipe/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static visionpipe::fuzz::ScratchFile scratch("calibration.yml");
  const auto& file = scratch.write(data, size);
  try {
    // The extrinsics file beside it never exists: OpenCV's two-file layout fails cleanly.
    (void)visionpipe::common::load_stereo_calibration(file, scratch.dir() / "missing-extrinsics.yml");
  } catch (const visionpipe::Error&) {
  }
  try {
    // The file as its own second file: a ROS camera_info pair (left and right) is read whole.
    (void)visionpipe::common::load_stereo_calibration(file, file);
  } catch (const visionpipe::Error&) {
  }
  return 0;
}
