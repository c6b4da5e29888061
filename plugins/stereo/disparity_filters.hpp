// The disparity post-processing every matcher can use, as stages of their own instead of copies
// inside each matcher: the functions (for tests and other stages) and the two stages.
//
// stereo.lr_check — left-right consistency.
// Purpose: keeps a left-view disparity d at x only where the right view's disparity at the pixel
//          it matches, x_r = round(x - d), is valid and within max_difference of d; every other
//          pixel (occluded, mismatched, or matched outside the image) becomes invalid. The right
//          map comes from a second matcher node with `view: right`: stereo.gc and stereo.sgm give
//          the right view positive disparities (x_l = x_r + d); OpenCV's right matchers
//          (stereo.bm, stereo.sgbm with view: right) give negative ones, and a right map whose
//          whole range is <= 0 is read that way (its values negated).
// Output:  the left map with the inconsistent pixels invalid.
// Errors:  process: the two maps differ in size (names the frame and both sizes).
//
// stereo.remove_small_segments — speckle removal, as cv::filterSpeckles on float maps.
// Purpose: joins 4-neighbours whose valid disparities differ by at most max_difference into
//          segments and invalidates every segment of at most max_size pixels (isolated blobs of
//          wrong disparities that a matcher leaves in occlusions and untextured areas).
// Output:  the map with those segments invalid.
//
//   - id: consistent
//     stage: stereo.lr_check
//     params: {max_difference: 1}
//     inputs: {left: match.disparity, right: match_right.disparity}
//   - id: despeckled
//     stage: stereo.remove_small_segments
//     params: {max_size: 100, max_difference: 1}
//     inputs: {disparity: consistent.disparity}
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe stereo.lr_check`.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::stereo {

// Invalidates the pixels of `left` (CV_32FC1, the left view) that fail the check against `right`
// (the right view; `right_negated`: its values are -d). Returns how many were invalidated.
std::int64_t left_right_check(cv::Mat& left, const cv::Mat& right, bool right_negated, float max_difference);

// Invalidates the segments of at most max_size pixels of `values` (CV_32FC1); returns how many
// pixels it invalidated. `labels` is scratch, reused.
std::int64_t remove_small_segments(cv::Mat& values, int max_size, float max_difference, std::vector<int>& labels);

class LeftRightCheck final : public Stage {
 public:
  static constexpr std::string_view kName = "stereo.lr_check";
  static constexpr std::string_view kSummary =
      "left-right consistency check of a left and a right disparity map (any matcher)";
  static constexpr InputPort<Disparity> kLeft{"left", "disparity of the left view"};
  static constexpr InputPort<Disparity> kRight{"right", "disparity of the right view (a matcher with view: right)"};
  static constexpr OutputPort<Disparity> kChecked{"disparity", "the left view's disparity, inconsistent pixels invalid"};

  struct Params {
    double max_difference = 1.0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kLeft).input(kRight).output(kChecked)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("invalidated_count", "count", MetricGoal::kNone, "pixels the check invalidated, over all frames");
  }
  explicit LeftRightCheck(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  std::uint64_t frames_ = 0, invalidated_ = 0;
};

class SmallSegmentRemoval final : public Stage {
 public:
  static constexpr std::string_view kName = "stereo.remove_small_segments";
  static constexpr std::string_view kSummary =
      "speckle removal: invalidates small segments of similar disparity (as cv::filterSpeckles)";
  static constexpr InputPort<Disparity> kDisparity{"disparity", "a disparity map"};
  static constexpr OutputPort<Disparity> kFiltered{"disparity", "the map with small segments invalid"};

  struct Params {
    int max_size = 100;
    double max_difference = 1.0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kDisparity).output(kFiltered)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("invalidated_count", "count", MetricGoal::kNone, "pixels removed, over all frames");
  }
  explicit SmallSegmentRemoval(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  std::vector<int> labels_;
  std::uint64_t frames_ = 0, invalidated_ = 0;
};

}  // namespace visionpipe::stereo
