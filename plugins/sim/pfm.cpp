#include "pfm.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include <visionpipe/error.hpp>
#include <visionpipe/io.hpp>

namespace visionpipe::sim {

std::string encode_pfm(const cv::Mat& map) {
  VP_CHECK(map.type() == CV_32FC1, "PFM: expected a CV_32FC1 map, got type " << map.type());
  std::ostringstream header;
  header << "Pf\n" << map.cols << ' ' << map.rows << "\n-1\n";
  std::string out = header.str();
  const size_t row_bytes = static_cast<size_t>(map.cols) * sizeof(float);
  out.reserve(out.size() + row_bytes * map.rows);
  for (int v = map.rows - 1; v >= 0; --v) {
    const char* row = map.ptr<char>(v);
    if constexpr (std::endian::native == std::endian::little) {
      out.append(row, row_bytes);
    } else {
      for (size_t i = 0; i < row_bytes; i += 4)
        for (int b = 3; b >= 0; --b) out.push_back(row[i + b]);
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
  in >> magic >> width >> height >> scale;
  if (!in || magic != "Pf" || width <= 0 || height <= 0 || scale == 0)
    VP_THROW("'" << path.string() << "' is not a one-channel PFM file (expected header 'Pf', width, height, scale)");
  in.get();  // the single whitespace after the scale
  // Checked against the file's size before allocating: a broken header must not ask for gigabytes.
  std::error_code ec;
  const std::uintmax_t file_bytes = std::filesystem::file_size(path, ec);
  const std::uintmax_t needed = static_cast<std::uintmax_t>(width) * static_cast<std::uintmax_t>(height) * sizeof(float);
  const std::streamoff header_bytes = in.tellg();
  if (ec || header_bytes < 0 || file_bytes - static_cast<std::uintmax_t>(header_bytes) < needed)
    VP_THROW("'" << path.string() << "' is truncated: its header claims " << width << "x" << height << " floats ("
                 << needed << " bytes), more than the file holds");
  cv::Mat map(height, width, CV_32FC1);
  const bool file_little = scale < 0;
  const bool swap = file_little != (std::endian::native == std::endian::little);
  const size_t row_bytes = static_cast<size_t>(width) * sizeof(float);
  for (int v = height - 1; v >= 0; --v) {
    char* row = map.ptr<char>(v);
    in.read(row, static_cast<std::streamsize>(row_bytes));
    if (!in) VP_THROW("'" << path.string() << "' is truncated: expected " << width << "x" << height << " floats");
    if (swap)
      for (size_t i = 0; i < row_bytes; i += 4) {
        std::swap(row[i], row[i + 3]);
        std::swap(row[i + 1], row[i + 2]);
      }
  }
  return map;
}

}  // namespace visionpipe::sim
