#include "visionpipe/common/png_file.hpp"

#include <string_view>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include <visionpipe/io.hpp>

namespace visionpipe::common {

void write_png_atomically(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", image, bytes)) VP_THROW("PNG encoding of '" << path.string() << "' failed");
  write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace visionpipe::common
