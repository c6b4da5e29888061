#include "disparity_writer.hpp"

#include <filesystem>
#include <vector>

#include <visionpipe/common/disparity_colormap.hpp>
#include <visionpipe/common/file_naming.hpp>
#include <visionpipe/common/png_file.hpp>
#include <visionpipe/common/pfm.hpp>

namespace visionpipe::io {
void DisparityWriter::Params::declare(ParamBinder<Params>& b) {
  b.field("directory", &Params::directory, "output folder, relative to the run's --output folder").output_path();
  b.field("filename", &Params::filename, "file name stem; {index} or {index:06} is the frame index")
      .check(common::stem_pattern_check());
  b.field("format", &Params::format, "pfm (float, Middlebury), png (colour-mapped), or both")
      .choices({"pfm", "png", "both"});
  b.field("colormap", &Params::colormap, "OpenCV colour map of the PNG")
      .choices(common::disparity_colormap_names());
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

void DisparityWriter::process(ProcessContext& ctx) {
  const std::uint64_t frame = ctx.frame_index();
  if (frame % static_cast<std::uint64_t>(params_.every) != 0) return;
  const Disparity& disparity = ctx.require(kDisparity);
  if (disparity.values.type() != CV_32FC1) VP_THROW("frame " << frame << ": the disparity map is not CV_32FC1");
  const std::filesystem::path stem = std::filesystem::path(params_.directory) / common::expand_stem(params_.filename, frame);
  if (params_.format != "png") {
    const std::filesystem::path file = stem.string() + ".pfm";
    try {
      common::write_pfm(file, disparity.values);
    } catch (const Error& e) {
      VP_THROW("frame " << frame << ": " << e.what());
    }
    ++files_written_;
  }
  if (params_.format != "pfm") {
    const std::filesystem::path file = stem.string() + ".png";
    try {
      common::write_png_atomically(file, common::colorize_disparity(disparity, params_.max_disparity, params_.colormap));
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

}  // namespace visionpipe::io
