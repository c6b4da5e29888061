// stereo.ncc — zero-mean normalised cross-correlation (ZNCC) window matching with a left-right
// consistency check, on a rectified pair: a float disparity map.
//
// Purpose: the correlation matcher of the service-robot paper (its head stereo pair). For every
//          left pixel and every disparity d of the search range the block_size x block_size windows
//          around (x, y) in the left image and (x - d, y) in the right image are compared by
//            ZNCC = sum (L - mean L)(R - mean R) / sqrt(sum (L - mean L)^2 * sum (R - mean R)^2),
//          which does not change when a window's brightness or contrast does (the two cameras of a
//          pair rarely expose alike). The disparity with the largest ZNCC wins (winner-take-all),
//          refined to sub-pixel by a parabola through its neighbours' scores (subpixel: true).
//          Invalid (Disparity::kInvalid): left windows whose standard deviation is below
//          min_stddev (no texture to correlate), best scores below min_correlation, and, with
//          disp12_max_diff >= 0, pixels failing the left-right check: the right view's own
//          winner at x - d (taken from the same scores, so the check costs no second match) must
//          lie within disp12_max_diff of d. Candidates whose right window falls outside the right
//          image are not searched; the images are extended by reflection (BORDER_REFLECT_101) so
//          that border pixels have full windows.
//          The window sums are integers (exact), so the map is the same bit for bit whatever the
//          number of threads: rows are matched in stripes with cv::parallel_for_, each stripe
//          starting its running sums afresh. BGR input is converted to gray (cv::cvtColor).
//          ROI and view: right work as in stereo.bm; view: right is the right view's winner map
//          from the same scores (no second match). Inside a ROI the map equals the full-image
//          match except where a pixel's left-right partner searches past the crop (within
//          num_disparities - roi_context of the ROI's right edge); the invalidation counts are
//          of the whole crop.
// Output:  float pixels, x_right = x_left - d. The working-range parameters are validate-only, as
//          in stereo.bm (matcher_common.hpp).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe stereo.ncc`.
// Errors:  process: images not 8-bit, left/right sizes or channel counts differ, an image side
//          smaller than block_size (names the frame), a ROI with view: right.
//
//   - id: match
//     stage: stereo.ncc
//     params: {num_disparities: 16, block_size: 9}
//     inputs: {left: rectify.left, right: rectify.right}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

#include "matcher_common.hpp"

namespace visionpipe::stereo {

class NccMatcher final : public Stage {
 public:
  static constexpr std::string_view kName = "stereo.ncc";
  static constexpr std::string_view kSummary =
      "zero-mean NCC window matching with a left-right check, float disparity, optional ROI";
  static constexpr InputPort<Image> kLeft{"left", "rectified left image (8-bit gray or BGR)"};
  static constexpr InputPort<Image> kRight{"right", "rectified right image, same size and channels"};
  static constexpr OutputPort<Disparity> kDisparity{"disparity", "disparity of the left (or right) view, float px"};

  struct Params {
    int num_disparities = 64;
    int min_disparity = 0;
    int block_size = 9;
    double min_correlation = 0.0;
    double min_stddev = 1.0;
    int disp12_max_diff = 1;
    bool subpixel = true;
    int roi_context = 8;
    std::string view = "left";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kLeft).input(kRight).input(kRoiPort).output(kDisparity)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("roi_frames_count", "count", MetricGoal::kNone, "frames matched inside a region of interest")
        .metric("low_texture_invalidated_count", "count", MetricGoal::kNone,
                "pixels left invalid because their window's standard deviation is below min_stddev")
        .metric("low_correlation_invalidated_count", "count", MetricGoal::kNone,
                "pixels left invalid because their best score is below min_correlation")
        .metric("lr_check_invalidated_count", "count", MetricGoal::kNone, "pixels the left-right check invalidated");
  }
  explicit NccMatcher(const Params& params);

  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // What one match counted (summed into the metrics).
  struct Counts {
    std::uint64_t low_texture = 0, low_correlation = 0, lr_check = 0;
  };
  // The map of `left`/`right` (8-bit gray, one size, sides >= block_size) for the configured
  // view into `values` (CV_32FC1). Public for tests that call it on a bare pair.
  Counts match(const cv::Mat& left, const cv::Mat& right, cv::Mat& values);

  // Rows are matched in this many stripes at most (a fixed count, so the work split does not
  // depend on the number of threads; the result does not either).
  static constexpr int kStripes = 16;

 private:
  // Per-stripe buffers, reused across frames.
  struct StripeScratch {
    std::vector<std::int32_t> column_sums;  // [d][padded x]: sum over the window rows of L * R(x - d)
    std::vector<float> scores;              // [x][d]: ZNCC of the current row; -2 = not searched
    std::vector<int> left_best, right_best; // integer winners of the row per view; -1 = none
    std::vector<double> left_sum, right_sum, left_variance, right_variance;  // window sums of the row
    Counts counts;
  };

  Params params_;
  cv::Mat gray_left_, gray_right_, padded_left_, padded_right_;
  cv::Mat sum_left_, square_sum_left_, sum_right_, square_sum_right_;  // integral images (CV_64F)
  std::vector<StripeScratch> stripes_;
  std::uint64_t frames_ = 0, roi_frames_ = 0, low_texture_ = 0, low_correlation_ = 0, lr_check_ = 0;
};

}  // namespace visionpipe::stereo
