#include "wls_filter.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/ximgproc/edge_filter.hpp>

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

cv::ximgproc::DisparityWLSFilter& WlsFilter::confidence_filter() {
  if (!filter_) {
    filter_ = cv::ximgproc::createDisparityWLSFilterGeneric(/*use_confidence=*/true);
    filter_->setLambda(params_.lambda);
    filter_->setSigmaColor(params_.sigma_color);
    // OpenCV compares x16 fixed-point disparities against this threshold.
    filter_->setLRCthresh(static_cast<int>(std::lround(params_.lrc_threshold * kDisparityScale)));
    filter_->setDepthDiscontinuityRadius(params_.depth_discontinuity_radius);
  }
  return *filter_;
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

  // The columns OpenCV's matchers can fill (x >= min + num), as createDisparityWLSFilter sets.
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
      float_to_fixed(left_disparity.values, min_d, left_fixed_);
      float_to_fixed(right_disparity->values, right_disparity->min_disparity, right_fixed_);
      auto& f = confidence_filter();
      f.filter(left_fixed_, guide.mat, filtered_fixed_, right_fixed_, roi);
      fixed_to_float(filtered_fixed_, min_d, out.values);
      ctx.put(kConfidence, Image{f.getConfidenceMap().clone(), left_disparity.camera});
    } else {
      smooth_with_validity(left_disparity.values, guide.mat, roi, out.values);
    }
  } catch (const cv::Exception& e) {
    VP_THROW("frame " << frame << ": OpenCV's WLS filter failed: " << e.err);
  }
  ctx.put(kFiltered, std::move(out));
}

void WlsFilter::smooth_with_validity(const cv::Mat& disparity, const cv::Mat& guide, const cv::Rect& roi,
                                     cv::Mat& out) {
  // The confidence branch of DisparityWLSFilter, with confidence = 255 where the matcher found a
  // disparity and 0 elsewhere: filtered = FGS(d * c) / FGS(c). OpenCV's own no-confidence branch
  // would smooth the invalid marker value ((min - 1) * 16) into the neighbouring disparities.
  const cv::Mat d = disparity(roi);
  confidence_.create(d.size(), CV_32FC1);
  weighted_.create(d.size(), CV_32FC1);
  for (int y = 0; y < d.rows; ++y) {
    const float* src = d.ptr<float>(y);
    float* c = confidence_.ptr<float>(y);
    float* w = weighted_.ptr<float>(y);
    for (int x = 0; x < d.cols; ++x) {
      const bool valid = Disparity::is_valid(src[x]);
      c[x] = valid ? 255.f : 0.f;
      w[x] = valid ? src[x] * 255.f : 0.f;
    }
  }
  const cv::Ptr<cv::ximgproc::FastGlobalSmootherFilter> fgs =
      cv::ximgproc::createFastGlobalSmootherFilter(guide(roi), params_.lambda, params_.sigma_color);
  fgs->filter(weighted_, weighted_);
  fgs->filter(confidence_, confidence_);
  out.create(disparity.size(), CV_32FC1);
  out.setTo(Disparity::kInvalid);
  // Where no valid disparity contributes at all the result stays invalid rather than 0 / 0.
  constexpr float kMinConfidence = 1e-3f;
  for (int y = 0; y < d.rows; ++y) {
    const float* w = weighted_.ptr<float>(y);
    const float* c = confidence_.ptr<float>(y);
    float* dst = out.ptr<float>(y + roi.y) + roi.x;
    for (int x = 0; x < d.cols; ++x) dst[x] = c[x] > kMinConfidence ? w[x] / c[x] : Disparity::kInvalid;
  }
}

Metrics WlsFilter::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  return m;
}

}  // namespace visionpipe::stereo
