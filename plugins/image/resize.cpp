#include "resize.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include <visionpipe/common/interpolation.hpp>

namespace visionpipe::image {

namespace {
constexpr int kMaxSide = 16384;
}  // namespace

void Resize::Params::declare(ParamBinder<Params>& b) {
  b.field("scale", &Params::scale, "factor applied to width and height")
      .max(8)
      .check({"> 0", [](const ParamValue& v) -> std::string {
                const double* d = std::get_if<double>(&v);
                const std::int64_t* i = std::get_if<std::int64_t>(&v);
                const double x = d ? *d : i ? static_cast<double>(*i) : 1.0;
                if (!(x > 0.0)) return "must be greater than 0, got " + format_value(v);
                return {};
              }});
  b.field("width", &Params::width, "output width, 0 = follow height keeping the aspect ratio")
      .range(0, kMaxSide)
      .unit("px");
  b.field("height", &Params::height, "output height, 0 = follow width keeping the aspect ratio")
      .range(0, kMaxSide)
      .unit("px");
  b.field("interpolation", &Params::interpolation, "how pixels are resampled (area is best for shrinking)")
      .choices({"nearest", "linear", "cubic", "area", "lanczos4"});
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.scale != 1.0 && (p.width > 0 || p.height > 0))
      issues.push_back({"scale", "set either `scale` or `width`/`height`, not both"});
  });
}

Resize::Resize(const Params& params)
    : params_(params), interpolation_flag_(common::interpolation_flag(params.interpolation)) {}

cv::Size Resize::output_size(cv::Size in) const {
  auto rounded = [](double v) { return std::max(1, static_cast<int>(std::lround(v))); };
  if (params_.width > 0 && params_.height > 0) return {params_.width, params_.height};
  if (params_.width > 0) return {params_.width, rounded(static_cast<double>(in.height) * params_.width / in.width)};
  if (params_.height > 0) return {rounded(static_cast<double>(in.width) * params_.height / in.height), params_.height};
  return {rounded(in.width * params_.scale), rounded(in.height * params_.scale)};
}

void Resize::process(ProcessContext& ctx) {
  const Packet* in = ctx.input(kIn.name);
  const Image& image = ctx.require(kIn);
  if (image.mat.empty()) VP_THROW("frame " << ctx.frame_index() << ": cannot resize an empty image");
  const cv::Size size = output_size(image.mat.size());
  if (size == image.mat.size()) {
    ctx.emit(kOut.name, *in);  // nothing to do: share, do not copy
    return;
  }
  if (size.width > kMaxSide || size.height > kMaxSide)
    VP_THROW("frame " << ctx.frame_index() << ": resizing " << image.mat.cols << "x" << image.mat.rows
                      << " gives " << size.width << "x" << size.height << ", larger than " << kMaxSide
                      << " px on a side");
  Image out;
  out.camera = image.camera;
  try {
    cv::resize(image.mat, out.mat, size, 0, 0, interpolation_flag_);
  } catch (const cv::Exception& e) {
    VP_THROW("frame " << ctx.frame_index() << ": cannot resize the image: " << e.err);
  }
  ctx.put(kOut, std::move(out));
}

}  // namespace visionpipe::image
