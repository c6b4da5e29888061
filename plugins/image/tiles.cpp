#include "tiles.hpp"

#include <opencv2/imgproc.hpp>

#include <visionpipe/common/interpolation.hpp>

namespace visionpipe::image {

void Join::Params::declare(ParamBinder<Params>& b) {
  b.field("columns", &Params::columns, "images per row of the grid").range(1, 64);
  b.field("camera", &Params::camera, "the joined frame's camera name").check(checks::non_empty());
}

void Join::process(ProcessContext& ctx) {
  const auto images = ctx.batch(kImages);
  const std::uint64_t frame = ctx.frame_index();
  if (images.empty() || !images[0]) VP_THROW("frame " << frame << ": image.join has no image on connection 0");
  const cv::Mat& first = images[0]->mat;
  const int columns = params_.columns;
  const int rows = static_cast<int>((images.size() + static_cast<size_t>(columns) - 1) / static_cast<size_t>(columns));
  Image out;
  out.camera = params_.camera;
  out.mat = cv::Mat::zeros(first.rows * rows, first.cols * columns, first.type());
  for (size_t k = 0; k < images.size(); ++k) {
    if (!images[k]) VP_THROW("frame " << frame << ": image.join has no image on connection " << k);
    const cv::Mat& m = images[k]->mat;
    if (m.size() != first.size() || m.type() != first.type())
      VP_THROW("frame " << frame << ": connection " << k << "'s image is " << m.cols << "x" << m.rows << " type " << m.type()
                        << ", connection 0's " << first.cols << "x" << first.rows << " type " << first.type()
                        << ": the views of one frame are alike");
    const int r = static_cast<int>(k) / columns, c = static_cast<int>(k) % columns;
    m.copyTo(out.mat(cv::Rect(c * first.cols, r * first.rows, first.cols, first.rows)));
  }
  ctx.put(kImage, std::move(out));
}

void Split::Params::declare(ParamBinder<Params>& b) {
  b.field("columns", &Params::columns, "tiles per row").range(1, 64);
  b.field("rows", &Params::rows, "rows of tiles").range(1, 64);
  b.field("scale", &Params::scale, "each tile's scale (the paper's scaling)").range(0.01, 16);
  b.field("interpolation", &Params::interpolation, "how a scaled tile is resampled (area is best for shrinking)")
      .choices({"nearest", "linear", "cubic", "area", "lanczos4"});
  b.field("names", &Params::names, "each tile's camera name, row by row; empty = the image's camera and /k");
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    const size_t tiles = static_cast<size_t>(p.columns) * static_cast<size_t>(p.rows);
    if (!p.names.empty() && p.names.size() != tiles)
      issues.push_back({"names", "gives " + std::to_string(p.names.size()) + " names for " + std::to_string(tiles) +
                                     " tiles (columns x rows)"});
  });
}

Split::Split(const Params& params)
    : params_(params), interpolation_flag_(common::interpolation_flag(params.interpolation)) {}

void Split::open(const OpenContext& ctx) {
  ctx.set_output_size(kTiles.name, static_cast<size_t>(params_.columns) * static_cast<size_t>(params_.rows));
}

void Split::process(ProcessContext& ctx) {
  const Image& in = ctx.require(kImage);
  const std::uint64_t frame = ctx.frame_index();
  if (in.mat.cols % params_.columns != 0 || in.mat.rows % params_.rows != 0)
    VP_THROW("frame " << frame << ": a " << in.mat.cols << "x" << in.mat.rows << " image does not cut into " << params_.columns
                      << " x " << params_.rows << " equal tiles");
  const int w = in.mat.cols / params_.columns, h = in.mat.rows / params_.rows;
  for (int r = 0; r < params_.rows; ++r)
    for (int c = 0; c < params_.columns; ++c) {
      const size_t k = static_cast<size_t>(r * params_.columns + c);
      Image tile;
      tile.camera = params_.names.empty() ? in.camera + "/" + std::to_string(k) : params_.names[k];
      const cv::Mat view = in.mat(cv::Rect(c * w, r * h, w, h));
      if (params_.scale == 1.0) tile.mat = view.clone();
      else cv::resize(view, tile.mat, cv::Size(), params_.scale, params_.scale, interpolation_flag_);
      ctx.put_at(kTiles, k, std::move(tile));
    }
}

}  // namespace visionpipe::image
