// Helpers shared by the io stages: colour modes, value checks and file-name ordering.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::io {

// The strictly-positive check the SDK's inclusive ranges cannot express (e.g. fps > 0).
ValueCheck positive();

// cv::imread flags for the `color` parameter: "color" (BGR), "gray", "unchanged" (as stored,
// keeping alpha and 16-bit depth).
int imread_flags(const std::string& color);

// cv::imread of `file` with `flags`; throws naming the frame and the file when it is no readable image.
cv::Mat read_image(const std::string& file, int flags, std::uint64_t frame);

// True when `a` sorts before `b` in natural order: digit runs compare by value, so "frame2.png"
// comes before "frame10.png". Ties fall back to plain byte order, so the order is total.
bool natural_less(std::string_view a, std::string_view b);

// Sort paths in natural order of their full path string.
void natural_sort(std::vector<std::string>& paths);

// "{index}" / "{index:06}" / "{camera}" file-name patterns of io.image_writer and
// io.labelled_image_writer: the shared parser (visionpipe/common/file_naming.hpp) plus an image
// extension OpenCV can write.
struct FilenamePattern {
  // Empty when `pattern` is well-formed, else what is wrong with it.
  static std::string problem(const std::string& pattern);
  // The file name for one frame. `pattern` must be well-formed.
  static std::string expand(const std::string& pattern, std::uint64_t index, const std::string& camera);
};

}  // namespace visionpipe::io
