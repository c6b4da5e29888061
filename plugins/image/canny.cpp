#include "canny.hpp"

#include <opencv2/imgproc.hpp>

namespace visionpipe::image {

void Canny::Params::declare(ParamBinder<Params>& b) {
  b.field("low_threshold", &Params::low_threshold, "hysteresis low threshold: weaker gradients are never edges")
      .min(0);
  b.field("high_threshold", &Params::high_threshold, "hysteresis high threshold: stronger gradients start edges")
      .min(0);
  b.field("aperture_size", &Params::aperture_size, "Sobel aperture size").range(3, 7).check(checks::odd()).unit("px");
  b.field("l2_gradient", &Params::l2_gradient, "use the exact L2 gradient magnitude instead of |dx| + |dy|");
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.low_threshold > p.high_threshold)
      issues.push_back({"low_threshold", "must not exceed high_threshold (" + format_value(p.high_threshold) +
                                             "), got " + format_value(p.low_threshold)});
  });
}

void Canny::process(ProcessContext& ctx) {
  const Image& image = ctx.require(kIn);
  if (image.mat.depth() != CV_8U || image.mat.empty())
    VP_THROW("frame " << ctx.frame_index() << ": Canny needs a non-empty 8-bit image, got "
                      << image.mat.cols << "x" << image.mat.rows << " of depth "
                      << cv::depthToString(image.mat.depth()) << " (convert it first)");
  Image out;
  out.camera = image.camera;
  try {
    cv::Canny(image.mat, out.mat, params_.low_threshold, params_.high_threshold, params_.aperture_size,
              params_.l2_gradient);
  } catch (const cv::Exception& e) {
    VP_THROW("frame " << ctx.frame_index() << ": Canny failed: " << e.err);
  }
  ctx.put(kOut, std::move(out));
}

}  // namespace visionpipe::image
