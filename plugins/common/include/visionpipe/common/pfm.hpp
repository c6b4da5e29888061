// PFM (Portable Float Map), the one codec for float maps on disk (disparity, depth): what
// io.disparity_writer and sim.dataset_writer write and eval.disparity reads as ground truth.
//   "Pf\n<width> <height>\n<scale>\n" then width*height float32 values, rows from BOTTOM to TOP;
//   a negative scale means little-endian values (|scale| is not used). We write scale -1.
// Readable by OpenCV's imread (IMREAD_UNCHANGED), the Middlebury SDK and most stereo tools.
//
// "No value" — the one rule:
//   in memory  Disparity::kInvalid (-inf), as the SDK's Disparity says;
//   on disk    +inf, Middlebury's convention (its ground truth marks unknown pixels so): every
//              non-finite value (-inf, +inf, NaN) is written as +inf;
//   read back  every non-finite value becomes Disparity::kInvalid, whoever wrote the file.
// Finite values pass unchanged both ways (a depth map's 0 = no surface is a finite value and stays
// 0; its meaning is the depth format's, not the codec's).
#pragma once

#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

namespace visionpipe::common {

// The PFM document of a CV_32FC1 map (little-endian, non-finite values as +inf). Throws
// visionpipe::Error for another type.
std::string encode_pfm(const cv::Mat& map);
// encode_pfm written atomically (temporary file + rename); throws naming the file.
void write_pfm(const std::filesystem::path& path, const cv::Mat& map);
// Reads a one-channel "Pf" file of either byte order; non-finite values become Disparity::kInvalid.
// A three-channel "PF" file, a malformed header or a truncated body throws naming the file.
cv::Mat read_pfm(const std::filesystem::path& path);

}  // namespace visionpipe::common
