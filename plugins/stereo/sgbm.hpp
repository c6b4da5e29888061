// stereo.sgbm — semi-global block matching (cv::StereoSGBM) on a rectified pair.
//
// Purpose: the accurate matcher, in all of OpenCV's modes: sgbm (5 directions), hh (full 8-path
//          Hirschmüller, memory-hungry), sgbm_3way (3 directions, faster), hh4 (4 paths). Every
//          cv::StereoSGBM parameter is a stage parameter, with ranges that exclude the values
//          OpenCV would silently replace (P1 <= 0 -> 2, P2 <= P1 -> P1 + 1, pre_filter_cap < 15 ->
//          15, an even cap -> cap + 1, disp12_max_diff <= 0 -> 1, uniqueness_ratio < 0 -> 10).
//          Gray and BGR 8-bit images are matched as they are (SGBM uses all channels); OpenCV's
//          advice is P1 = 8 * channels * block_size^2, P2 = 32 * channels * block_size^2.
//          ROI and view: right work as in stereo.bm; inside the ROI the result differs from a
//          full-image match near the ROI border because SGBM's paths start at the crop border
//          (roi_context pushes that border away).
//          Reconfigurable (runtime profiles): p1, p2 and uniqueness_ratio; the matcher is made
//          again with the new values before the next frame.
// Output:  float pixels, x_right = x_left - d; invalid = Disparity::kInvalid. The working-range
//          parameters are validate-only, as in stereo.bm (matcher_common.hpp).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe stereo.sgbm`.
// Errors:  process: images not 8-bit, left/right sizes or channel counts differ (names the
//          frame), a ROI with view: right.
//
//   - id: match
//     stage: stereo.sgbm
//     params: {num_disparities: 16, block_size: 5, p1: 200, p2: 800, mode: sgbm}
//     inputs: {left: rectify.left, right: rectify.right}
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/calib3d.hpp>

#include <visionpipe/visionpipe.hpp>

#include "matcher_common.hpp"

namespace visionpipe::stereo {

class SemiGlobalMatcher final : public Stage {
 public:
  static constexpr std::string_view kName = "stereo.sgbm";
  static constexpr std::string_view kSummary =
      "semi-global block matching (cv::StereoSGBM, all modes), float disparity, optional ROI";
  static constexpr InputPort<Image> kLeft{"left", "rectified left image (8-bit gray or BGR)"};
  static constexpr InputPort<Image> kRight{"right", "rectified right image, same size and channels"};
  static constexpr OutputPort<Disparity> kDisparity{"disparity", "disparity of the left (or right) view, float px"};

  struct Params {
    int num_disparities = 64;
    int min_disparity = 0;
    int block_size = 5;
    int p1 = 200;
    int p2 = 800;
    int disp12_max_diff = 1;
    int pre_filter_cap = 15;
    int uniqueness_ratio = 10;
    int speckle_window_size = 0;
    int speckle_range = 0;
    std::string mode = "sgbm";
    int roi_context = 16;
    std::string view = "left";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kLeft).input(kRight).input(kRoiPort).output(kDisparity)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("roi_frames_count", "count", MetricGoal::kNone, "frames matched inside a region of interest");
  }
  explicit SemiGlobalMatcher(const Params& params);

  void process(ProcessContext& ctx) override;
  void reconfigure(const OpenContext& ctx, const Params& params);
  Metrics metrics() const override;

  static cv::Ptr<cv::StereoSGBM> make_matcher(const Params& params);
  static int mode_flag(const std::string& mode);

 private:
  Params params_;
  cv::Ptr<cv::StereoMatcher> matcher_;
  OpenCvMatcherState state_;
};

}  // namespace visionpipe::stereo
