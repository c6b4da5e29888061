// PFM (Portable Float Map) for one-channel float images, as Middlebury stores disparities:
//   "Pf\n<width> <height>\n<scale>\n" then width*height float32 values, rows from BOTTOM to TOP;
//   a negative scale means little-endian values (|scale| is not used for disparities).
// Header-only; used by eval.disparity (ground truth) and io.disparity_writer.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <opencv2/core.hpp>

#include <visionpipe/error.hpp>

namespace visionpipe::stereo::pfm {

// The PFM document of a CV_32FC1 image: little-endian (scale -1), rows bottom to top. Non-finite
// values are written as +infinity, Middlebury's "no disparity".
inline std::string encode(const cv::Mat& values) {
  CV_Assert(values.type() == CV_32FC1);
  std::ostringstream header;
  header << "Pf\n" << values.cols << ' ' << values.rows << "\n-1\n";
  std::string out = header.str();
  const size_t row_bytes = static_cast<size_t>(values.cols) * sizeof(float);
  const size_t offset = out.size();
  out.resize(offset + row_bytes * static_cast<size_t>(values.rows));
  char* dst = out.data() + offset;
  const float inf = std::numeric_limits<float>::infinity();
  for (int y = values.rows - 1; y >= 0; --y) {
    const float* src = values.ptr<float>(y);
    for (int x = 0; x < values.cols; ++x) {
      float v = std::isfinite(src[x]) ? src[x] : inf;
      std::uint32_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      if constexpr (std::endian::native == std::endian::big) bits = __builtin_bswap32(bits);
      std::memcpy(dst, &bits, sizeof bits);
      dst += sizeof bits;
    }
  }
  return out;
}

// Reads a one-channel PFM ("Pf"); a three-channel "PF" file is refused. Throws naming the file.
inline cv::Mat read(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) VP_THROW("cannot open PFM file '" << file.string() << "'");
  std::string magic;
  int width = 0, height = 0;
  double scale = 0;
  in >> magic;
  if (magic == "PF") VP_THROW("PFM file '" << file.string() << "' has three channels (PF); a disparity map has one (Pf)");
  if (magic != "Pf") VP_THROW("file '" << file.string() << "' is not a PFM file (it does not start with 'Pf')");
  if (!(in >> width >> height >> scale) || width <= 0 || height <= 0 || scale == 0)
    VP_THROW("PFM file '" << file.string() << "' has a malformed header (expected width, height and a non-zero scale)");
  in.get();  // the single whitespace character after the scale
  in.clear();  // a header that ends the file leaves no values: refused below as truncated
  // Checked before allocating: a header may claim more than any memory holds.
  const std::streamoff data_start = in.tellg();
  in.seekg(0, std::ios::end);
  const auto data_bytes = static_cast<std::uint64_t>(in.tellg() - data_start);
  in.seekg(data_start);
  if (data_bytes / sizeof(float) / static_cast<std::uint64_t>(width) < static_cast<std::uint64_t>(height))
    VP_THROW("PFM file '" << file.string() << "' is truncated: its header says " << width << "x" << height
                          << " floats, it holds " << data_bytes << " bytes of values");
  const bool little = scale < 0;
  cv::Mat values(height, width, CV_32FC1);
  for (int y = height - 1; y >= 0; --y) {
    in.read(reinterpret_cast<char*>(values.ptr<float>(y)), static_cast<std::streamsize>(width * sizeof(float)));
    if (!in)
      VP_THROW("PFM file '" << file.string() << "' is truncated: expected " << width << "x" << height << " floats");
    const bool swap = little != (std::endian::native == std::endian::little);
    if (swap) {
      auto* bits = values.ptr<std::uint32_t>(y);
      for (int x = 0; x < width; ++x) bits[x] = __builtin_bswap32(bits[x]);
    }
  }
  return values;
}

}  // namespace visionpipe::stereo::pfm
