#include "wls_filter.hpp"

#include <algorithm>
#include <cmath>

#include "matcher_common.hpp"

namespace visionpipe::stereo {

void WlsFilter::Params::declare(ParamBinder<Params>& b) {
  b.field("lambda", &Params::lambda, "smoothing strength (larger = smoother)").range(0, 1e7);
  b.field("sigma_color", &Params::sigma_color, "sensitivity to edges of the guide image (smaller = sharper)")
      .range(1e-3, 1e3);
  b.field("lrc_threshold", &Params::lrc_threshold,
          "left-right consistency tolerance for the confidence map (right_disparity only)")
      .unit("px").range(0, 1e4);
  b.field("depth_discontinuity_radius", &Params::depth_discontinuity_radius,
          "radius of the low-confidence band around depth edges (right_disparity only)")
      .unit("px").range(0, 255);
}

cv::ximgproc::DisparityWLSFilter& WlsFilter::filter(bool with_confidence) {
  cv::Ptr<cv::ximgproc::DisparityWLSFilter>& f = with_confidence ? confident_ : plain_;
  if (!f) {
    f = cv::ximgproc::createDisparityWLSFilterGeneric(with_confidence);
    f->setLambda(params_.lambda);
    f->setSigmaColor(params_.sigma_color);
    // OpenCV compares x16 fixed-point disparities against this threshold.
    f->setLRCthresh(static_cast<int>(std::lround(params_.lrc_threshold * kDisparityScale)));
    f->setDepthDiscontinuityRadius(params_.depth_discontinuity_radius);
  }
  return *f;
}

void WlsFilter::process(ProcessContext& ctx) {
  const Disparity& left_disparity = ctx.require(kDisparity);
  const Image& guide = ctx.require(kLeft);
  const auto right_disparity = ctx.get(kRightDisparity);
  const std::uint64_t frame = ctx.frame_index();
  if (guide.mat.empty() || guide.mat.depth() != CV_8U || (guide.mat.channels() != 1 && guide.mat.channels() != 3))
    VP_THROW("frame " << frame << ": the guide image 'left' must be 8-bit gray or BGR");
  if (left_disparity.values.size() != guide.mat.size())
    VP_THROW("frame " << frame << ": disparity is " << left_disparity.values.cols << "x" << left_disparity.values.rows
                      << " but the guide image is " << guide.mat.cols << "x" << guide.mat.rows);
  const int min_d = left_disparity.min_disparity, num_d = left_disparity.num_disparities;
  if (right_disparity) {
    if (right_disparity->values.size() != left_disparity.values.size())
      VP_THROW("frame " << frame << ": right_disparity is " << right_disparity->values.cols << "x"
                        << right_disparity->values.rows << " but disparity is " << left_disparity.values.cols << "x"
                        << left_disparity.values.rows);
    const int expected_min = -(min_d + num_d) + 1;
    if (right_disparity->min_disparity != expected_min || right_disparity->num_disparities != num_d)
      VP_THROW("frame " << frame << ": right_disparity searched [" << right_disparity->min_disparity << ", "
                        << right_disparity->min_disparity + right_disparity->num_disparities - 1
                        << "] but the left disparity's range [" << min_d << ", " << min_d + num_d - 1
                        << "] needs the mirrored range [" << expected_min << ", " << expected_min + num_d - 1
                        << "]: run the right matcher with the same parameters and view: right");
  }

  ++frames_;
  float_to_fixed(left_disparity.values, min_d, left_fixed_);
  // The columns OpenCV's matchers can fill (x >= min + num - 1 + 1), as createDisparityWLSFilter sets.
  const int left_offset = std::clamp(min_d + num_d, 0, guide.mat.cols);
  const cv::Rect roi(left_offset, 0, guide.mat.cols - left_offset, guide.mat.rows);
  Disparity out;
  out.min_disparity = min_d;
  out.num_disparities = num_d;
  out.camera = left_disparity.camera;
  if (roi.empty()) {
    out.values.create(guide.mat.size(), CV_32FC1);
    out.values.setTo(Disparity::kInvalid);
    ctx.put(kFiltered, std::move(out));
    return;
  }
  try {
    if (right_disparity) {
      float_to_fixed(right_disparity->values, right_disparity->min_disparity, right_fixed_);
      auto& f = filter(true);
      f.filter(left_fixed_, guide.mat, filtered_fixed_, right_fixed_, roi);
      ctx.put(kConfidence, Image{f.getConfidenceMap().clone(), left_disparity.camera});
    } else {
      filter(false).filter(left_fixed_, guide.mat, filtered_fixed_, cv::noArray(), roi);
    }
  } catch (const cv::Exception& e) {
    VP_THROW("frame " << frame << ": OpenCV's WLS filter failed: " << e.err);
  }
  fixed_to_float(filtered_fixed_, min_d, out.values);
  ctx.put(kFiltered, std::move(out));
}

Metrics WlsFilter::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  return m;
}

}  // namespace visionpipe::stereo
