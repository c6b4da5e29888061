// stereo.sgm — semi-global matching of our own (Hirschmüller 2008): census data term, 8 paths.
//
// Purpose: the fast accurate matcher, robust to exposure and response differences between the two
//          cameras. Cost (data_terms.hpp, shared with stereo.gc): the Hamming distance of census
//          strings (census_window x census_window, the default), the absolute difference of rank
//          transforms (rank, rank_window), 32 (1 - ZNCC) of zncc_window windows (zncc), or
//          Birchfield–Tomasi on raw intensities (bt, capped at data_truncation grey levels);
//          optionally plus the gradient term gradient_weight * min(|dL - dR|, gradient_truncation)
//          (data_terms.hpp; off by default: it wins tsukuba, cones and teddy and loses venus and
//          sawtooth at every setting tried, pipelines/measurement/sgm-gradient.yaml).
//          Aggregated along 8 paths with the penalties p1 (a change of 1 px) and p2 (larger
//          jumps), p2 lowered across intensity edges of the left image:
//          P2 = max(p1, p2 * T / (T + |dI|)), T = p2_intensity_scale; p2 is given for a pair
//          smoothness_width (320, the width it was chosen at) pixels wide and grows with the pair's width (a jump is paid once
//          per crossing, the data along the whole path: at twice the resolution the same p2 lets
//          twice as many spurious jumps through; matcher_common.hpp), p1 is not scaled (a slant's
//          1-px steps per pixel do not change with the resolution). Winner-take-all, a
//          uniqueness test (uniqueness_ratio, as cv::StereoSGBM's), a parabola for sub-pixel
//          values and a 3x3 median of the valid disparities (median_filter, Hirschmüller's
//          post-filter). The exact definitions, the arithmetic and the memory: sgm_matcher.hpp.
//          p1, p2 are in the data term's unit (differing census bits, rank levels, 1/32 of
//          1 - ZNCC, or grey levels for bt); the defaults are for census 5x5 (24 bits) and were
//          chosen on the six shared Middlebury pairs at 320 px width (pipelines/measurement/sgm.yaml
//          has the table); census beats or ties rank and zncc there on every pair, plain and with the
//          right view altered (sgm-rank.yaml, sgm-zncc.yaml), so it is the default. The median
//          lowers the error on all six pairs, plain and altered (tsukuba 5.62 -> 4.33 % at native
//          size), so it is on by default.
//          Threads: the run's (cv::parallel_for_); the map is bit-identical at any thread count.
//          No left-right check inside: stereo.lr_check takes this stage's left and right views
//          (view: right matches the mirrored, swapped pair).
//          Prior (optional input, stereo.support_points' map of the same view): where it is
//          valid, every disparity further than prior_radius (+ prior_spread, the optional
//          second input: the reach of the prior's triangle) from it costs prior_penalty more
//          before the aggregation (a soft narrowing of the search, sgm_matcher.hpp); where it is
//          invalid the full range is searched. Without the input the matcher is unchanged (the
//          figures above). prior_radius and prior_penalty: pipelines/measurement/sgm-prior.yaml.
// Output:  float pixels, x_right = x_left - d; Disparity::kInvalid where no candidate lies in
//          the right image or the uniqueness test failed. The working-range parameters are
//          validate-only, as in stereo.bm (matcher_common.hpp).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe stereo.sgm`.
// Errors:  configure: p2 < p1 (names the key). process: images not 8-bit, left/right sizes or
//          channel counts differ, the prior's (or its spread's) size differs from the images' or
//          it names another camera than the matched view, a spread without a prior (names the frame).
//
//   - id: match
//     stage: stereo.sgm
//     params: {num_disparities: 64}
//     inputs: {left: rectify.left, right: rectify.right}
#pragma once

#include <cstdint>
#include <string>

#include <visionpipe/visionpipe.hpp>

#include "matcher_common.hpp"
#include "sgm_matcher.hpp"

namespace visionpipe::stereo {

class OwnSemiGlobalMatcher final : public Stage {
 public:
  static constexpr std::string_view kName = "stereo.sgm";
  static constexpr std::string_view kSummary =
      "semi-global matching (census, rank, ZNCC or Birchfield-Tomasi, 8 paths, adaptive P2, median), float disparity";
  static constexpr InputPort<Image> kLeft{"left", "rectified left image (8-bit gray or BGR)"};
  static constexpr InputPort<Image> kRight{"right", "rectified right image, same size and channels"};
  static constexpr InputPort<Disparity> kPrior{
      "prior",
      "optional disparity prior of the matched view (stereo.support_points): costs outside prior +- prior_radius "
      "are raised by prior_penalty; invalid pixels keep the full range",
      false};
  static constexpr InputPort<Disparity> kPriorSpread = kPriorSpreadPort;
  static constexpr OutputPort<Disparity> kDisparity{"disparity", "disparity of the left (or right) view, float px"};

  struct Params {
    int num_disparities = 64;
    int min_disparity = 0;
    std::string data_term = "census";
    int census_window = 5;
    int rank_window = 5;
    int zncc_window = 5;
    double gradient_weight = 0;
    int gradient_truncation = 16;
    int data_truncation = 20;
    int p1 = 20;
    int p2 = 64;
    int smoothness_width = 320;
    int p2_intensity_scale = 16;
    int uniqueness_ratio = 0;
    bool subpixel = true;
    bool median_filter = true;
    int prior_radius = 6;
    int prior_penalty = 8;
    std::string view = "left";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kLeft).input(kRight).input(kPrior).input(kPriorSpread).output(kDisparity)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("uniqueness_invalidated_count", "count", MetricGoal::kNone,
                "pixels the uniqueness test invalidated, over all frames")
        .metric("sgm_p2", "", MetricGoal::kNone, "p2 of the last frame, scaled to the pair's width (data-term units)")
        .metric("sgm_memory_bytes", "bytes", MetricGoal::kNone, "memory of the matcher's buffers");
  }
  explicit OwnSemiGlobalMatcher(const Params& params);

  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  static sgm::SgmOptions options_of(const Params& params);

 private:
  Params params_;
  sgm::SgmOptions options_;
  sgm::SgmMatcher matcher_;
  cv::Mat unused_left_, unused_right_;
  MirrorScratch mirror_;
  cv::Mat mirrored_prior_, mirrored_spread_;
  std::uint64_t frames_ = 0, rejected_ = 0;
  int last_p2_ = 0;
};

}  // namespace visionpipe::stereo
