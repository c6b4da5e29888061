// visionpipe/common: an image written as a PNG file, atomically (temporary name, then rename:
// include/visionpipe/io.hpp), for the sinks that keep a picture (eval.top_view, eval.disparity's
// error maps, io.disparity_writer, io.tum_rgbd_writer, depth.fit_linear's plot).
#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

namespace visionpipe::common {

// Throws visionpipe::Error naming `path` when the image cannot be encoded or the file written.
void write_png_atomically(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace visionpipe::common
