// stereo.bm — block matching (cv::StereoBM) on a rectified pair: a float disparity map.
//
// Purpose: the fast local matcher. Every cv::StereoBM parameter is a stage parameter, with the
//          range OpenCV accepts checked at validate time rather than failing at the first frame.
//          BGR input is converted to gray with cv::cvtColor (StereoBM matches gray images only);
//          gray input is matched as it is, without a copy.
//          With a `roi` packet (stereo.roi, left-image pixels) only the ROI is matched: both images
//          are cropped to the ROI widened by the disparity range (and `roi_context` pixels of
//          context), matched, and the ROI's disparities are pasted into a full-size map whose other
//          pixels are invalid. An empty ROI matches nothing. Inside the ROI the result equals a
//          full-image match except where speckle filtering joins regions across the ROI border.
//          view: right computes the right view's disparity the way cv::ximgproc::createRightMatcher
//          does (for stereo.wls_filter's right_disparity input); no ROI then.
// Ports:   in  left (image), right (image)       rectified pair, 8-bit gray or BGR, same size
//              roi (stereo.roi, optional)        region of the left image to match
//          out disparity (disparity)             float pixels, x_right = x_left - d;
//                                                invalid (< min_disparity) = Disparity::kInvalid
// Params:  num_disparities      int 16..2048, multiple of 16   search range (px)        default 64
//          min_disparity        int -2048..2048                smallest disparity (px)  default 0
//          block_size           int 5..255, odd                SAD window side (px)     default 21
//          pre_filter_type      enum xsobel | normalized_response                       default xsobel
//          pre_filter_size      int 5..255, odd                normalized_response window (px) default 9
//          pre_filter_cap       int 1..63                      pre-filter clip value    default 31
//          texture_threshold    int >= 0                       min texture (SAD of x-derivative) default 10
//          uniqueness_ratio     int >= 0 (%)                   best must beat 2nd by this margin default 15
//          speckle_window_size  int >= 0 (px)                  largest speckle removed; 0 = off default 0
//          speckle_range        int >= 0 (px)                  disparity step inside a speckle default 0
//          disp12_max_diff      int >= -1 (px)                 left-right check; -1 = off default -1
//          roi_context          int 0..1024 (px)               context around a ROI, added to the
//                                                              block half-size               default 8
//          view                 enum left | right              which view's disparity   default left
//          working_distance_m, baseline_m, horizontal_fov_deg, image_width_px   validate-only
//                               (m, m, deg, px; 0 = no check): `visionpipe validate` warns when the
//                               search range cannot reach the nearest working distance
//                               (d = f*B/Z, f = (W/2)/tan(FOV/2); matcher_common.hpp)
// Errors:  process: images not 8-bit, left/right sizes differ, an image side not larger than block_size
//          (names the frame), a ROI with view: right.
// Metrics: frames_count, roi_frames_count (frames matched inside a ROI).
//
//   - id: match
//     stage: stereo.bm
//     params: {num_disparities: 16, block_size: 11}
//     inputs: {left: rectify.left, right: rectify.right}
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/calib3d.hpp>

#include <visionpipe/visionpipe.hpp>

#include "matcher_common.hpp"

namespace visionpipe::stereo {

class BlockMatcher final : public Stage {
 public:
  static constexpr std::string_view kName = "stereo.bm";
  static constexpr std::string_view kSummary = "block matching (cv::StereoBM), float disparity, optional ROI";
  static constexpr InputPort<Image> kLeft{"left", "rectified left image (8-bit gray or BGR)"};
  static constexpr InputPort<Image> kRight{"right", "rectified right image, same size"};
  static constexpr OutputPort<Disparity> kDisparity{"disparity", "disparity of the left (or right) view, float px"};

  struct Params {
    int num_disparities = 64;
    int min_disparity = 0;
    int block_size = 21;
    std::string pre_filter_type = "xsobel";
    int pre_filter_size = 9;
    int pre_filter_cap = 31;
    int texture_threshold = 10;
    int uniqueness_ratio = 15;
    int speckle_window_size = 0;
    int speckle_range = 0;
    int disp12_max_diff = -1;
    int roi_context = 8;
    std::string view = "left";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() { return Contract{}.input(kLeft).input(kRight).input(kRoiPort).output(kDisparity); }
  explicit BlockMatcher(const Params& params);

  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // The configured OpenCV matcher (for tests comparing with a direct call).
  static cv::Ptr<cv::StereoBM> make_matcher(const Params& params);

 private:
  Params params_;
  cv::Ptr<cv::StereoMatcher> matcher_;
  OpenCvMatcherState state_;
};

}  // namespace visionpipe::stereo
