// sim: PFM (Portable Float Map) files for depth and disparity maps.
//
// Format: ASCII header "Pf\n<width> <height>\n-1\n" (Pf = one channel; a negative scale means
// little-endian), then width*height float32 values, rows from the BOTTOM of the image to the top.
// Readable by OpenCV's imread (IMREAD_UNCHANGED), the Middlebury SDK and most stereo tools.
// Values are written unchanged: depth in metres with 0 = no surface; disparity in pixels with -inf
// (visionpipe::Disparity::kInvalid) = no surface.
#pragma once

#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

namespace visionpipe::sim {

// The file contents for a CV_32FC1 map.
std::string encode_pfm(const cv::Mat& map);
// Written atomically (temporary file + rename).
void write_pfm(const std::filesystem::path& path, const cv::Mat& map);
// Reads "Pf" files of either byte order; throws visionpipe::Error naming the file on bad input.
cv::Mat read_pfm(const std::filesystem::path& path);

}  // namespace visionpipe::sim
