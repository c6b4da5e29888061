// What stereo.bm, stereo.sgbm and stereo.wls_filter share: input checks, the fixed-point to float
// conversion, and ROI matching (crop with a disparity margin, match, paste back).
#pragma once

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

#include "stereo_geometry.hpp"

namespace visionpipe::stereo {

// OpenCV's matchers write disparity * 16 as CV_16S (StereoMatcher::DISP_SCALE).
inline constexpr int kDisparityScale = 16;

// Left/right images as the matcher needs them: both 8-bit, the same size, gray when `need_gray`
// (BGR is converted with cv::cvtColor into `scratch_*`; gray input is used as it is, no copy).
// Throws naming the frame: empty image, not 8-bit, sizes or channel counts differ.
struct MatcherInputs {
  cv::Mat left, right;
};
MatcherInputs prepare_inputs(const Image& left, const Image& right, bool need_gray, std::uint64_t frame,
                             cv::Mat& scratch_left, cv::Mat& scratch_right);

// CV_16S (x16) -> float pixels into `out` (allocated when needed); values below
// min_disparity * 16 (OpenCV writes (min_disparity - 1) * 16 there) become Disparity::kInvalid.
void fixed_to_float(const cv::Mat& fixed, int min_disparity, cv::Mat& out);
// The inverse, for OpenCV filters that take CV_16S: kInvalid -> (min_disparity - 1) * 16.
void float_to_fixed(const cv::Mat& values, int min_disparity, cv::Mat& out);

// Where to match for a region of interest of the left image.
struct RoiPlan {
  cv::Rect roi;   // the ROI clipped to the image (may be empty)
  cv::Rect crop;  // the window both images are cropped to: the ROI widened by the disparity range
                  // (to the left for positive disparities, to the right for negative ones), plus
                  // `context` pixels on every side, clipped to the image
};
// context: pixels of image context around the ROI so that block windows and pre-filters see the
// same pixels as in a full-image match. min_size: smallest crop side (OpenCV refuses a block
// larger than the image); the crop grows symmetrically, within the image, to reach it.
RoiPlan plan_roi(const cv::Rect& roi, cv::Size image_size, int min_disparity, int num_disparities, int context,
                 int min_size);

// Runs `matcher` on the full images, or on the crop of `roi` when it is set, and returns the
// disparity of the left view as floats. With a ROI, pixels outside it are kInvalid and an empty
// ROI matches nothing (all kInvalid). `scratch` is reused across frames.
struct MatchScratch {
  cv::Mat fixed;  // CV_16S result of the matcher
};
Disparity run_matcher(cv::StereoMatcher& matcher, const MatcherInputs& in, const Roi* roi, int context,
                      int min_size, std::uint64_t frame, MatchScratch& scratch);

// What stereo.bm and stereo.sgbm do per frame once their inputs are prepared: refuse an ROI for
// the right view or in another camera, then match the left view (with the ROI) or, for
// view == "right", the swapped pair with a right matcher (createRightMatcher's matcher runs on
// (right, left), so its map belongs to the right view). The result names its camera.
Disparity match_view(cv::StereoMatcher& matcher, const std::string& view, const MatcherInputs& in,
                     const Image& left, const Image& right, const Roi* roi, int block_size, int roi_context,
                     std::uint64_t frame, MatchScratch& scratch);

// The `roi` input port the matchers share.
inline constexpr InputPort<Roi> kRoiPort{
    "roi", "optional region of the left image to match (stereo.roi); absent = whole image, empty = nothing",
    false};

}  // namespace visionpipe::stereo
