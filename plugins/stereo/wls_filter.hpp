// stereo.wls_filter — edge-aware smoothing of a disparity map (cv::ximgproc::DisparityWLSFilter).
//
// Purpose: fills holes and smooths a matcher's disparity along the left image's edges (weighted
//          least squares / fast global smoother). Decision on the right matcher: the stage does
//          not run a matcher itself; it takes the left view's disparity from an upstream
//          stereo.bm / stereo.sgbm node and, optionally, the right view's disparity from a second
//          node of the same stage with the same parameters plus `view: right` (which builds the
//          right matcher with cv::ximgproc::createRightMatcher, exactly as OpenCV's sample does).
//          The two matchers then run in parallel, and their parameters live in one place each.
//          With right_disparity, this is OpenCV's DisparityWLSFilter with its left-right
//          confidence (lrc_threshold, depth_discontinuity_radius), and the confidence map is
//          emitted. Without it, the same weighted smoothing (cv::ximgproc fast global smoother)
//          with confidence 255 where the matcher found a disparity and 0 elsewhere, which fills
//          holes; OpenCV's no-confidence mode would instead smooth the invalid marker value
//          into the neighbouring disparities.
//          Only the columns where a matcher can produce a disparity (x >= min + num disparities)
//          are filtered, as createDisparityWLSFilter(matcher) does; other pixels stay invalid.
// Output:  filtered float px, invalid = Disparity::kInvalid; `confidence` (CV_32F, 0..255) only
//          with right_disparity.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe stereo.wls_filter`.
// Errors:  process: disparity and guide of different sizes, right_disparity of another size or
//          whose range does not mirror the left one (min_r = -(min + num) + 1, same num; names
//          the frame and both ranges).
//
//   - id: wls
//     stage: stereo.wls_filter
//     params: {lambda: 8000, sigma_color: 1.5}
//     inputs: {disparity: match.disparity, left: rectify.left, right_disparity: match_right.disparity}
#pragma once

#include <cstdint>

#include <opencv2/ximgproc/disparity_filter.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::stereo {

class WlsFilter final : public Stage {
 public:
  static constexpr std::string_view kName = "stereo.wls_filter";
  static constexpr std::string_view kSummary =
      "WLS disparity post-filter (cv::ximgproc), optionally with left-right confidence";
  static constexpr InputPort<Disparity> kDisparity{"disparity", "disparity of the left view"};
  static constexpr InputPort<Image> kLeft{"left", "left image, the guide"};
  static constexpr InputPort<Disparity> kRightDisparity{
      "right_disparity", "disparity of the right view (a matcher with view: right)", false};
  static constexpr OutputPort<Disparity> kFiltered{"disparity", "filtered disparity of the left view"};
  static constexpr OutputPort<Image> kConfidence{"confidence", "left-right confidence, CV_32F 0..255"};

  struct Params {
    double lambda = 8000.0;
    double sigma_color = 1.5;
    double lrc_threshold = 1.5;
    int depth_discontinuity_radius = 2;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kDisparity).input(kLeft).input(kRightDisparity).output(kFiltered).output(kConfidence)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed");
  }
  explicit WlsFilter(const Params& params) : params_(params) {}

  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  cv::ximgproc::DisparityWLSFilter& confidence_filter();
  void smooth_with_validity(const cv::Mat& disparity, const cv::Mat& guide, const cv::Rect& roi, cv::Mat& out);

  Params params_;
  cv::Ptr<cv::ximgproc::DisparityWLSFilter> filter_;  // with left-right confidence
  cv::Mat left_fixed_, right_fixed_, filtered_fixed_;
  cv::Mat confidence_, weighted_;  // scratch of the validity-weighted smoothing
  std::uint64_t frames_ = 0;
};

}  // namespace visionpipe::stereo
