#include "disparity_writer.hpp"

#include <filesystem>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "file_naming.hpp"
#include "stereo/pfm.hpp"

namespace visionpipe::stereo_io {
namespace {

int colormap_flag(const std::string& name) {
  if (name == "jet") return cv::COLORMAP_JET;
  if (name == "inferno") return cv::COLORMAP_INFERNO;
  if (name == "magma") return cv::COLORMAP_MAGMA;
  if (name == "plasma") return cv::COLORMAP_PLASMA;
  if (name == "viridis") return cv::COLORMAP_VIRIDIS;
  if (name == "bone") return cv::COLORMAP_BONE;
  if (name == "gray") return -1;
  return cv::COLORMAP_TURBO;
}

}  // namespace

void DisparityWriter::Params::declare(ParamBinder<Params>& b) {
  b.field("directory", &Params::directory, "output folder, relative to the run's --output folder").output_path();
  b.field("filename", &Params::filename, "file name stem; {index} or {index:06} is the frame index")
      .check(stem_pattern_check());
  b.field("format", &Params::format, "pfm (float, Middlebury), png (colour-mapped), or both")
      .choices({"pfm", "png", "both"});
  b.field("colormap", &Params::colormap, "OpenCV colour map of the PNG")
      .choices({"turbo", "jet", "inferno", "magma", "plasma", "viridis", "bone", "gray"});
  b.field("max_disparity", &Params::max_disparity, "top of the PNG colour scale; 0 = the map's searched range")
      .unit("px").range(0, 1e5);
  b.field("every", &Params::every, "write frames whose index is a multiple of this").min(1);
}

void DisparityWriter::open(const OpenContext&) {
  std::error_code ec;
  std::filesystem::create_directories(params_.directory, ec);
  if (ec) VP_THROW("cannot create folder '" << params_.directory << "': " << ec.message());
  files_written_ = 0;
}

cv::Mat DisparityWriter::colorize(const Disparity& disparity, double max_disparity, const std::string& colormap) {
  const double low = max_disparity > 0 ? 0.0 : disparity.min_disparity;
  const double high = max_disparity > 0 ? max_disparity : disparity.min_disparity + disparity.num_disparities;
  const double span = high > low ? high - low : 1.0;
  cv::Mat gray(disparity.values.size(), CV_8UC1);
  cv::Mat invalid(disparity.values.size(), CV_8UC1);
  for (int y = 0; y < gray.rows; ++y) {
    const float* d = disparity.values.ptr<float>(y);
    unsigned char* g = gray.ptr<unsigned char>(y);
    unsigned char* bad = invalid.ptr<unsigned char>(y);
    for (int x = 0; x < gray.cols; ++x) {
      bad[x] = Disparity::is_valid(d[x]) ? 0 : 255;
      g[x] = bad[x] ? 0 : cv::saturate_cast<unsigned char>((d[x] - low) * 255.0 / span);
    }
  }
  cv::Mat bgr;
  const int flag = colormap_flag(colormap);
  if (flag < 0)
    cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  else
    cv::applyColorMap(gray, bgr, flag);
  bgr.setTo(cv::Scalar::all(0), invalid);
  return bgr;
}

void DisparityWriter::process(ProcessContext& ctx) {
  const std::uint64_t frame = ctx.frame_index();
  if (frame % static_cast<std::uint64_t>(params_.every) != 0) return;
  const Disparity& disparity = ctx.require(kDisparity);
  if (disparity.values.type() != CV_32FC1) VP_THROW("frame " << frame << ": the disparity map is not CV_32FC1");
  const std::filesystem::path stem = std::filesystem::path(params_.directory) / expand_stem(params_.filename, frame);
  if (params_.format != "png") {
    const std::filesystem::path file = stem.string() + ".pfm";
    try {
      write_file_atomically(file, stereo::pfm::encode(disparity.values));
    } catch (const Error& e) {
      VP_THROW("frame " << frame << ": " << e.what());
    }
    ++files_written_;
  }
  if (params_.format != "pfm") {
    const std::filesystem::path file = stem.string() + ".png";
    std::vector<unsigned char> bytes;
    if (!cv::imencode(".png", colorize(disparity, params_.max_disparity, params_.colormap), bytes))
      VP_THROW("frame " << frame << ": PNG encoding of '" << file.string() << "' failed");
    try {
      write_file_atomically(file, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
    } catch (const Error& e) {
      VP_THROW("frame " << frame << ": " << e.what());
    }
    ++files_written_;
  }
}

Metrics DisparityWriter::metrics() const {
  Metrics m;
  m.values["files_written_count"] = static_cast<double>(files_written_);
  return m;
}

}  // namespace visionpipe::stereo_io
