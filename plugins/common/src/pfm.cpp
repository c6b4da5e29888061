#include "visionpipe/common/pfm.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include <visionpipe/error.hpp>
#include <visionpipe/io.hpp>
#include <visionpipe/types.hpp>

namespace visionpipe::common {

std::string encode_pfm(const cv::Mat& map) {
  VP_CHECK(map.type() == CV_32FC1, "PFM: expected a CV_32FC1 map, got type " << map.type());
  std::ostringstream header;
  header << "Pf\n" << map.cols << ' ' << map.rows << "\n-1\n";
  std::string out = header.str();
  const size_t row_bytes = static_cast<size_t>(map.cols) * sizeof(float);
  const size_t offset = out.size();
  out.resize(offset + row_bytes * static_cast<size_t>(map.rows));
  char* dst = out.data() + offset;
  const float no_value = std::numeric_limits<float>::infinity();
  for (int v = map.rows - 1; v >= 0; --v) {
    const float* row = map.ptr<float>(v);
    for (int u = 0; u < map.cols; ++u) {
      const float value = std::isfinite(row[u]) ? row[u] : no_value;
      std::uint32_t bits;
      std::memcpy(&bits, &value, sizeof bits);
      if constexpr (std::endian::native == std::endian::big) bits = __builtin_bswap32(bits);
      std::memcpy(dst, &bits, sizeof bits);
      dst += sizeof bits;
    }
  }
  return out;
}

void write_pfm(const std::filesystem::path& path, const cv::Mat& map) {
  write_file_atomically(path, encode_pfm(map));
}

cv::Mat read_pfm(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) VP_THROW("cannot open PFM file '" << path.string() << "'");
  std::string magic;
  int width = 0, height = 0;
  double scale = 0;
  in >> magic;
  if (magic == "PF") VP_THROW("PFM file '" << path.string() << "' has three channels (PF); a float map has one (Pf)");
  if (magic != "Pf") VP_THROW("file '" << path.string() << "' is not a PFM file (it does not start with 'Pf')");
  if (!(in >> width >> height >> scale) || width <= 0 || height <= 0 || scale == 0)
    VP_THROW("PFM file '" << path.string() << "' has a malformed header (expected width, height and a non-zero scale)");
  in.get();  // the single whitespace after the scale
  cv::Mat map(height, width, CV_32FC1);
  const bool file_little = scale < 0;
  const bool swap = file_little != (std::endian::native == std::endian::little);
  for (int v = height - 1; v >= 0; --v) {
    in.read(reinterpret_cast<char*>(map.ptr<float>(v)), static_cast<std::streamsize>(width * sizeof(float)));
    if (!in) VP_THROW("PFM file '" << path.string() << "' is truncated: expected " << width << "x" << height << " floats");
    auto* bits = map.ptr<std::uint32_t>(v);
    if (swap)
      for (int u = 0; u < width; ++u) bits[u] = __builtin_bswap32(bits[u]);
    float* row = map.ptr<float>(v);
    for (int u = 0; u < width; ++u)
      if (!std::isfinite(row[u])) row[u] = Disparity::kInvalid;
  }
  return map;
}

}  // namespace visionpipe::common
