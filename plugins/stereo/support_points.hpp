// stereo.support_points — robust support points and the disparity prior of their triangulation
// (ELAS: Geiger, Roser and Urtasun, "Efficient Large-Scale Stereo Matching", ACCV 2010).
//
// Purpose: a per-pixel disparity prior a dense matcher narrows its search with (stereo.sgm's
//          `prior` input). Candidates on a grid of grid_step px are matched over the whole range
//          by summed census costs; only the textured, unique, left-right consistent and not
//          isolated ones are kept (the tests and their parameters: support_matcher.hpp, after
//          ELAS's); their Delaunay triangulation (cv::Subdiv2D) gives every pixel inside a
//          triangle the plane through its three points.
//          Why support points and not a coarse-to-fine prior: a pyramid's coarse level loses thin
//          structures and small near objects (its disparity range shrinks with it, and a wrong
//          coarse value drags the fine search away), while a support point is matched at full
//          resolution with the full range and is dropped, not guessed, where the match is
//          ambiguous; the triangulation then carries the confident disparities across the
//          textureless areas between them, which is where SGM's paths lose the signal (ELAS's
//          argument, and the later Middlebury generations' difficulty).
//          The defaults are ELAS's MIDDLEBURY preset where it has one (grid 5, uniqueness 15 %,
//          left-right 2 px, isolated: 5 neighbours within 5 cells and 5 px, corners added);
//          census 5x5 summed over 5x5 and min_texture 4 grey levels replace ELAS's Sobel
//          descriptor and its texture threshold, checked on the six shared pairs
//          (pipelines/measurement/sgm-prior.yaml has the table).
//          Threads: the run's (cv::parallel_for_ over grid rows); the result does not depend on
//          them.
// Output:  prior: float disparities of the view (x_right = x_left - d), Disparity::kInvalid where
//          no triangle covers the pixel (outside the points' convex hull; everywhere when fewer
//          than 3 points were kept, e.g. a textureless pair: a matcher then searches the full
//          range there). support: the kept points as a sparse map (kInvalid elsewhere), for
//          inspection. spread: per pixel of a triangle, how far its three points' disparities
//          reach from the prior (0 inside a planar patch, the depth step across an occlusion
//          edge; 0 where there is no prior): stereo.sgm widens its band by it, so a triangle that
//          spans a depth edge keeps both depths in the search. view: right matches the mirrored,
//          swapped pair (as stereo.sgm).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe stereo.support_points`.
// Errors:  process: images not 8-bit, left/right sizes or channel counts differ (names the frame).
//
//   - id: prior
//     stage: stereo.support_points
//     params: {num_disparities: 64}
//     inputs: {left: rectify.left, right: rectify.right}
//   - id: match
//     stage: stereo.sgm
//     params: {num_disparities: 64}
//     inputs: {left: rectify.left, right: rectify.right, prior: prior.prior, prior_spread: prior.spread}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

#include "matcher_common.hpp"
#include "support_matcher.hpp"

namespace visionpipe::stereo {

class SupportPoints final : public Stage {
 public:
  static constexpr std::string_view kName = "stereo.support_points";
  static constexpr std::string_view kSummary =
      "robust support points (census, uniqueness, left-right, isolated removed) and the disparity prior of their "
      "Delaunay triangulation (ELAS)";
  static constexpr InputPort<Image> kLeft{"left", "rectified left image (8-bit gray or BGR)"};
  static constexpr InputPort<Image> kRight{"right", "rectified right image, same size and channels"};
  static constexpr OutputPort<Disparity> kPrior{
      "prior", "the plane of the triangle of support points over each pixel, float px; invalid outside every triangle"};
  static constexpr OutputPort<Disparity> kSpread{
      "spread", "how far the triangle's three points reach from the prior, max(prior - lowest, highest - prior), px"};
  static constexpr OutputPort<Disparity> kSupport{"support", "the support points as a sparse map, invalid elsewhere"};

  struct Params {
    int num_disparities = 64;
    int min_disparity = 0;
    int grid_step = 5;
    int census_window = 5;
    int match_window = 5;
    double min_texture = 4.0;
    int uniqueness_ratio = 15;
    int max_lr_difference = 2;
    int neighbourhood = 5;
    int neighbour_difference = 5;
    int min_neighbours = 5;
    std::string border_points = "corners";
    std::string view = "left";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kLeft).input(kRight).output(kPrior).output(kSpread).output(kSupport)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("candidates_count", "count", MetricGoal::kNone, "grid candidates tried, over all frames")
        .metric("support_points_count", "count", MetricGoal::kNone,
                "candidates kept (border points not counted), over all frames")
        .metric("textureless_count", "count", MetricGoal::kNone, "candidates below min_texture, over all frames")
        .metric("ambiguous_count", "count", MetricGoal::kNone, "candidates failing the uniqueness test")
        .metric("inconsistent_count", "count", MetricGoal::kNone, "candidates failing the left-right test")
        .metric("isolated_count", "count", MetricGoal::kNone, "candidates removed as isolated")
        .metric("prior_coverage_pct", "%", MetricGoal::kNone, "share of pixels with a prior, over all frames");
  }
  explicit SupportPoints(const Params& params);

  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  static support::SupportOptions options_of(const Params& params);

 private:
  Params params_;
  support::SupportOptions options_;
  support::SupportMatcher matcher_;
  std::vector<support::SupportPoint> points_;
  cv::Mat unused_left_, unused_right_, support_scratch_, spread_scratch_;
  MirrorScratch mirror_;
  support::SupportCounts counts_;
  std::uint64_t frames_ = 0;
  double covered_pixels_ = 0, pixels_ = 0;
};

}  // namespace visionpipe::stereo
