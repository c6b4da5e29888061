#include "tum_rgbd_writer.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <visionpipe/common/png_file.hpp>

namespace visionpipe::io {

namespace {

// The benchmark's time stamps: seconds, six decimals (its file names are these).
std::string seconds_text(std::int64_t timestamp_ns) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6f", static_cast<double>(timestamp_ns) * 1e-9);
  return text;
}

}  // namespace

void TumRgbdWriter::Params::declare(ParamBinder<Params>& b) {
  b.field("folder", &Params::folder, "the recording's folder (rgb/, depth/, rgb.txt, depth.txt)").output_path();
  b.field("depth_scale", &Params::depth_scale, "16-bit depth value per metre (5000 in the TUM files)")
      .range(1, 1e6)
      .unit("1/m");
}

void TumRgbdWriter::open(const OpenContext&) {
  for (const char* sub : {"rgb", "depth"}) {
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(params_.folder) / sub, ec);
    if (ec) VP_THROW("cannot create folder '" << (std::filesystem::path(params_.folder) / sub).string() << "': " << ec.message());
  }
  rgb_rows_.clear();
  depth_rows_.clear();
  frames_ = out_of_range_ = 0;
}

void TumRgbdWriter::process(ProcessContext& ctx) {
  const Image& rgb = ctx.require(kRgb);
  const Image& depth = ctx.require(kDepth);
  const std::uint64_t frame = ctx.frame_index();
  if (rgb.mat.depth() != CV_8U || (rgb.mat.channels() != 1 && rgb.mat.channels() != 3))
    VP_THROW("frame " << frame << ": the colour image must be 8-bit with 1 or 3 channels, got OpenCV type " << rgb.mat.type());
  if (depth.mat.type() != CV_32FC1)
    VP_THROW("frame " << frame << ": the depth must be CV_32FC1 metres, got OpenCV type " << depth.mat.type());
  if (depth.mat.size() != rgb.mat.size())
    VP_THROW("frame " << frame << ": the depth is " << depth.mat.cols << "x" << depth.mat.rows << ", the colour image "
                      << rgb.mat.cols << "x" << rgb.mat.rows
                      << ": a TUM recording's depth is registered to the colour image, pixel for pixel (register it first, "
                         "e.g. depth.at_detections' aligned_depth)");
  const std::string stamp = seconds_text(ctx.timestamp_ns());
  if (frames_ > 0 && stamp == last_stamp_)
    VP_THROW("frame " << frame << ": timestamp " << stamp
                      << " s is the previous frame's to the microsecond: the two frames' files would have one name");

  cv::Mat values(depth.mat.size(), CV_16UC1);
  const double largest = 65535.0 / params_.depth_scale;
  for (int v = 0; v < depth.mat.rows; ++v) {
    const float* z = depth.mat.ptr<float>(v);
    std::uint16_t* out = values.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth.mat.cols; ++u) {
      if (!(z[u] > 0) || !std::isfinite(z[u])) {
        out[u] = 0;
      } else if (z[u] > largest) {
        out[u] = 0;
        ++out_of_range_;
      } else {
        out[u] = static_cast<std::uint16_t>(std::lround(z[u] * params_.depth_scale));
      }
    }
  }
  const std::string name = stamp + ".png";
  const std::filesystem::path folder(params_.folder);
  try {
    common::write_png_atomically(folder / "rgb" / name, rgb.mat);
    common::write_png_atomically(folder / "depth" / name, values);
  } catch (const Error& e) {
    VP_THROW("frame " << frame << ": " << e.what());
  }
  rgb_rows_.push_back(stamp + " rgb/" + name);
  depth_rows_.push_back(stamp + " depth/" + name);
  last_stamp_ = stamp;
  ++frames_;
}

void TumRgbdWriter::close() {
  const auto list = [&](const char* what, const std::vector<std::string>& rows) {
    std::string text = std::string("# ") + what + " (written by visionpipe io.tum_rgbd_writer)\n# timestamp filename\n";
    for (const std::string& row : rows) text += row + "\n";
    return text;
  };
  const std::filesystem::path folder(params_.folder);
  write_file_atomically(folder / "rgb.txt", list("color images", rgb_rows_));
  write_file_atomically(folder / "depth.txt", list("depth maps", depth_rows_));
}

Metrics TumRgbdWriter::metrics() const {
  return {{{"frames_written_count", static_cast<double>(frames_)},
           {"depth_out_of_range_count", static_cast<double>(out_of_range_)}}};
}

}  // namespace visionpipe::io
