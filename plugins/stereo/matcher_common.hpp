// What the stereo stages share. The matchers stereo.bm, stereo.sgbm and stereo.gc: the input checks
// (prepare_inputs), the ROI input (kRoiPort; check_roi_request refuses an ROI for the right view or
// another camera), ROI matching (plan_roi: crop with a disparity margin, match, paste back) and the
// check that a search range reaches the working distance (declare_working_range). The OpenCV
// matchers, stereo.bm and stereo.sgbm, also share run_matcher / match_view (stereo.gc runs its own
// graph-cut matcher on the plan). stereo.wls_filter uses the fixed-point <-> float conversion.
#pragma once

#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <visionpipe/geometry_types.hpp>
#include <visionpipe/visionpipe.hpp>

#include "data_terms.hpp"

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

// Refuses an ROI for the right view, or one in another camera than the left image (every matcher
// takes its ROI in left-image pixels); names the frame.
void check_roi_request(const Roi* roi, const std::string& view, const Image& left, std::uint64_t frame);

// What stereo.bm and stereo.sgbm do per frame once their inputs are prepared: refuse an ROI for
// the right view or in another camera, then match the left view (with the ROI) or, for
// view == "right", the swapped pair with a right matcher (createRightMatcher's matcher runs on
// (right, left), so its map belongs to the right view). The result names its camera.
Disparity match_view(cv::StereoMatcher& matcher, const std::string& view, const MatcherInputs& in,
                     const Image& left, const Image& right, const Roi* roi, int block_size, int roi_context,
                     std::uint64_t frame, MatchScratch& scratch);

// --- the OpenCV matcher stages (stereo.bm, stereo.sgbm) -------------------------------------------

// `left` for view "left"; for "right", cv::ximgproc::createRightMatcher(left), the right view's matcher.
cv::Ptr<cv::StereoMatcher> matcher_for_view(const cv::Ptr<cv::StereoMatcher>& left, const std::string& view);

// The cross check both declare: a speckle window with range 0 would only join equal disparities.
void check_speckle_range(int speckle_window_size, int speckle_range, std::vector<ParamIssue>& issues);

// What an OpenCV matcher stage keeps across frames: scratch buffers (reused) and counts.
struct OpenCvMatcherState {
  cv::Mat gray_left, gray_right;  // BGR input converted for a matcher that needs gray
  MatchScratch match;
  std::uint64_t frames = 0, roi_frames = 0;
  // frames_count, roi_frames_count (frames matched inside a ROI).
  Metrics metrics() const;
};

// How an OpenCV matcher stage matches one frame.
struct OpenCvMatchSettings {
  std::string view = "left";
  int block_size = 0;
  int roi_context = 0;
  bool need_gray = false;  // StereoBM takes gray images only
  int min_side = 0;        // both image sides must be larger (StereoBM: block_size); 0 = any size
};
// One frame: prepare_inputs, the size check, match_view; counted in `state`.
Disparity match_opencv_frame(cv::StereoMatcher& matcher, const OpenCvMatchSettings& settings, const Image& left,
                             const Image& right, const Roi* roi, std::uint64_t frame, OpenCvMatcherState& state);

// --- search range vs working distance (a validate-time warning) -----------------------------------
//
// A rectified pair of baseline B whose images are W px wide with horizontal field of view FOV has
// the focal length f = (W / 2) / tan(FOV / 2) px, and a point at distance Z (along the optical
// axis) has the disparity d = f B / Z. A matcher searching [min_disparity, min_disparity +
// num_disparities - 1] therefore matches nothing nearer than f B / (min_disparity +
// num_disparities - 1).

// f = (W / 2) / tan(FOV / 2), in px. `horizontal_fov_deg` in (0, 180).
double focal_length_px(double image_width_px, double horizontal_fov_deg);
// d = f B / Z, in px.
double expected_disparity_px(double baseline_m, double distance_m, double horizontal_fov_deg, double image_width_px);
// The smallest num_disparities (a multiple of 16, as OpenCV requires) whose range from
// `min_disparity` reaches `disparity_px`.
int num_disparities_to_reach(double disparity_px, int min_disparity);

// The empty string when [min_disparity, min_disparity + num_disparities - 1] reaches the expected
// disparity at working_distance_m, or when the check is off (working_distance_m 0); otherwise
// what is wrong, with the figures and the num_disparities that would cover it.
struct WorkingRange {
  double working_distance_m = 0;  // nearest distance the matcher must cover; 0 = no check
  double baseline_m = 0;
  double horizontal_fov_deg = 0;
  int image_width_px = 0;         // width of the images the matcher sees
};
std::string search_range_problem(const WorkingRange& range, int min_disparity, int num_disparities);
// The empty string, or which of baseline_m, horizontal_fov_deg, image_width_px are missing while
// working_distance_m is set (search_range_problem then reports the same).
std::string missing_geometry_problem(const WorkingRange& range);

// Declares the validate-only parameters working_distance_m, baseline_m, horizontal_fov_deg and
// image_width_px of a matcher, and a warn check (ParamBinder::warn_check): on the key
// num_disparities when the search range cannot reach the working distance, on the key
// working_distance_m when it is set without the geometry to check it. Matching does not read them.
template <class P>
void declare_working_range(ParamBinder<P>& b, int P::*num_disparities, int P::*min_disparity) {
  b.validate_only("working_distance_m", 0.0,
                  "nearest distance the search range must cover (validate warns otherwise); 0 = no check")
      .unit("m").range(0, 1e6);
  b.validate_only("baseline_m", 0.0, "baseline of the rectified pair, for the working-distance check")
      .unit("m").range(0, 1e3);
  b.validate_only("horizontal_fov_deg", 0.0, "horizontal field of view of the matched images, for the working-distance check")
      .unit("deg").range(0, 179.9);
  b.validate_only("image_width_px", 0, "width of the matched images, for the working-distance check")
      .unit("px").range(0, 1 << 20);
  b.warn_check([num_disparities, min_disparity](const P& p, const ParamValues& values, std::vector<ParamIssue>& issues) {
    WorkingRange range;
    range.working_distance_m = param_as<double>(values, "working_distance_m");
    range.baseline_m = param_as<double>(values, "baseline_m");
    range.horizontal_fov_deg = param_as<double>(values, "horizontal_fov_deg");
    range.image_width_px = param_as<int>(values, "image_width_px");
    if (const std::string missing = missing_geometry_problem(range); !missing.empty()) {
      issues.push_back({"working_distance_m", missing});
      return;
    }
    const std::string problem = search_range_problem(range, p.*min_disparity, p.*num_disparities);
    if (!problem.empty()) issues.push_back({"num_disparities", problem});
  });
}

// The data-term parameters stereo.gc and stereo.sgm share (data_terms.hpp): data_term, whose
// `choices` list the stage's default first, and each term's window (census_window, rank_window,
// zncc_window), and the gradient term added to any of them (gradient_weight, gradient_truncation,
// with the cross check weight * truncation <= kMaxGradientCost). P needs those six fields.
template <class P>
void declare_data_term_params(ParamBinder<P>& b, std::vector<std::string> choices) {
  b.field("data_term", &P::data_term,
          "bt: Birchfield-Tomasi on raw intensities; census: Hamming distance of census strings; rank: absolute "
          "difference of rank transforms; zncc: 1 - zero-mean NCC of windows (census, rank, zncc: robust to "
          "exposure and response differences between the views)")
      .choices(std::move(choices));
  b.field("census_window", &P::census_window, "census only: side of the census window")
      .unit("px").range(kMinCensusWindow, kMaxCensusWindow).check(checks::odd());
  b.field("rank_window", &P::rank_window, "rank only: side of the rank transform's window")
      .unit("px").range(kMinRankWindow, kMaxRankWindow).check(checks::odd());
  b.field("zncc_window", &P::zncc_window, "zncc only: side of the correlation window")
      .unit("px").range(kMinZnccWindow, kMaxZnccWindow).check(checks::odd());
  b.field("gradient_weight", &P::gradient_weight,
          "adds weight * min(|dL - dR|, gradient_truncation) to the data term, d the horizontal central "
          "difference of the grey images; 0 = off")
      .unit("data-term units per grey level/px").range(0, kMaxGradientWeight);
  b.field("gradient_truncation", &P::gradient_truncation,
          "the gradient term's derivative difference is capped here (gradient_weight > 0 only)")
      .unit("grey levels/px").range(1, kMaxGradientTruncation);
  b.cross_check([](const P& p, std::vector<ParamIssue>& issues) {
    if (p.gradient_weight * p.gradient_truncation > kMaxGradientCost)
      issues.push_back({"gradient_weight", "gradient_weight * gradient_truncation must be at most " +
                                               std::to_string(kMaxGradientCost) + " (data-term units)"});
  });
}

// Scale-free smoothness (stereo.gc's lambda, stereo.sgm's p2): the penalty is given for a pair
// `smoothness_width` pixels wide and grows in proportion to the matched pair's width, because a
// region's smoothness cost grows with its perimeter and its data cost with its area; 0 keeps the
// penalty as given at any size. P needs an int smoothness_width; `penalty` names the parameter.
template <class P>
void declare_smoothness_width(ParamBinder<P>& b, const std::string& penalty, int tuned_width) {
  b.field("smoothness_width", &P::smoothness_width,
          "the image width at which " + penalty + " applies as given (" + std::to_string(tuned_width) +
              ": the width it was tuned at); it grows in proportion to the pair's width, so one setting "
              "holds at any resolution; 0 = " + penalty + " as given at any size")
      .unit("px").range(0, 100000);
}

// `penalty` for a pair `width` pixels wide, given at `smoothness_width` (0: unchanged), rounded.
int scaled_to_width(int penalty, int width, int smoothness_width);

// The options stereo.gc and stereo.sgm fill alike from their parameters: the search range, the
// data term and its windows, the truncation.
template <class P, class Options>
void copy_common_matcher_options(const P& p, Options& o) {
  o.min_disparity = p.min_disparity;
  o.num_disparities = p.num_disparities;
  o.data_term = data_term_from_name(p.data_term);
  o.census_window = p.census_window;
  o.rank_window = p.rank_window;
  o.zncc_window = p.zncc_window;
  o.gradient = {p.gradient_weight, p.gradient_truncation};
  o.data_truncation = p.data_truncation;
}

// The right view's map of a pair as the left view's map of the mirrored, swapped pair (stereo.gc,
// stereo.sgm): x_l = x_r + d becomes x'_r = x'_l - d with x' = width - 1 - x. `match_left(left,
// right, values)` matches a pair for its left view into `values`; its result is returned.
struct MirrorScratch {
  cv::Mat left, right, values;
};
template <class MatchLeft>
auto match_right_view_mirrored(const cv::Mat& left, const cv::Mat& right, MirrorScratch& scratch, cv::Mat& values,
                               MatchLeft&& match_left) {
  cv::flip(right, scratch.left, 1);
  cv::flip(left, scratch.right, 1);
  auto result = match_left(scratch.left, scratch.right, scratch.values);
  cv::flip(scratch.values, values, 1);
  return result;
}

// The `prior_spread` input port of the matchers that take a support-point prior (stereo.sgm,
// stereo.gc), and the checks of a prior and its spread against the images (size, type, camera):
// VP_THROW naming the frame; a spread without a prior is refused too.
inline constexpr InputPort<Disparity> kPriorSpreadPort{
    "prior_spread", "optional: widens the prior's band per pixel by this many px (stereo.support_points' spread)",
    false};
void check_prior_inputs(const Disparity* prior, const Disparity* spread, cv::Size images, const std::string& camera,
                        const std::string& view, std::uint64_t frame);

// The `roi` input port the matchers share.
inline constexpr InputPort<Roi> kRoiPort{
    "roi", "optional region of the left image to match (stereo.roi); absent = whole image, empty = nothing",
    false};

}  // namespace visionpipe::stereo
